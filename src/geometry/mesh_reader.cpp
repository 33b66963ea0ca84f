#include "geometry/mesh_reader.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

#include "geometry/height_map.hpp"

#if GRIDSPH_HAVE_ASSIMP
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#endif

namespace gridsph::geometry {

Bounds bounds(const TriangleMesh& m) {
  Bounds b;
  bool first = true;
  for (const auto& t : m.triangles)
    for (uint32_t i : t) {
      const P3& p = m.vertices[i];
      for (int d = 0; d < 3; ++d) {
        if (first || p[d] < b.min[d]) b.min[d] = p[d];
        if (first || p[d] > b.max[d]) b.max[d] = p[d];
      }
      first = false;
    }
  return b;
}

namespace {
std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}
}  // namespace

bool is_height_map(const std::string& path) {
  const std::string ext = lower_extension(path);
  return ext == ".asc" || ext == ".csv";
}

namespace {
TriangleMesh read_assimp(const std::string& path);
}

TriangleMesh read_mesh(const std::string& path, double height_map_depth) {
  if (is_height_map(path))
    return height_map_solid(lower_extension(path) == ".csv" ? read_xyz_csv(path) : read_esri_ascii(path),
                            height_map_depth);
  return read_assimp(path);
}

namespace {

#if GRIDSPH_HAVE_ASSIMP

TriangleMesh read_with_assimp(const std::string& path) {
  Assimp::Importer importer;
  // Points and lines are dropped (they bound nothing); polygons become triangles. Assimp's own
  // vertex joining is per mesh, so the welding across meshes is done below.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_ValidateDataStructure | aiProcess_Triangulate | aiProcess_SortByPType);
  if (!scene || !scene->mRootNode) throw MeshError(std::string("not a mesh Assimp can read: ") + importer.GetErrorString());
  TriangleMesh m;
  std::map<P3, uint32_t> index;  // exact coordinates -> welded vertex
  auto vertex = [&](const aiVector3D& v) {
    const P3 p{double(v.x), double(v.y), double(v.z)};
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      throw MeshError("a vertex has a coordinate that is not a finite number");
    auto [it, added] = index.emplace(p, uint32_t(m.vertices.size()));
    if (added) m.vertices.push_back(p);
    return it->second;
  };
  // Meshes are taken as stored, without the node transforms: STL and PLY have none, and an OBJ's
  // groups share one frame.
  for (unsigned k = 0; k < scene->mNumMeshes; ++k) {
    const aiMesh* mesh = scene->mMeshes[k];
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;
      std::array<uint32_t, 3> t{};
      for (int j = 0; j < 3; ++j) {
        if (face.mIndices[j] >= mesh->mNumVertices) throw MeshError("a triangle names a vertex the file does not hold");
        t[size_t(j)] = vertex(mesh->mVertices[face.mIndices[j]]);
      }
      m.triangles.push_back(t);
    }
  }
  if (m.triangles.empty()) throw MeshError("the mesh file holds no triangle");
  return m;
}

double g_timeout_s = 30;

// Bytes through the pipe from the reading child to the parent.
void put(std::string& out, const void* p, size_t n) { out.append(static_cast<const char*>(p), n); }
bool write_all(int fd, const std::string& s) {
  for (size_t done = 0; done < s.size();) {
    const ssize_t w = ::write(fd, s.data() + done, s.size() - done);
    if (w <= 0) return false;
    done += size_t(w);
  }
  return true;
}

// Debian's Assimp is built with its internal assertions on, and they abort the process on some
// malformed files (measured: a truncated OBJ stops in TriangulateProcess.cpp). So the file is
// read in a child process: a malformed file then ends the child, not gridsph, and becomes a
// MeshError. The child sends back status, message or welded vertices and triangles.
TriangleMesh read_assimp(const std::string& path) {
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw MeshError("cannot open the mesh file (missing or unreadable)");
    if (probe.peek() == std::ifstream::traits_type::eof()) throw MeshError("the mesh file is empty (0 bytes)");
  }
  int fd[2];
  if (::pipe(fd) != 0) throw MeshError("cannot read the mesh: no pipe for the reading process");
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fd[0]), ::close(fd[1]);
    throw MeshError("cannot read the mesh: no reading process (fork failed)");
  }
  if (pid == 0) {  // the child: read, send, leave without running the parent's exit handlers
    ::close(fd[0]);
    std::string out;
    try {
      const TriangleMesh m = read_with_assimp(path);
      const uint64_t nv = m.vertices.size(), nt = m.triangles.size();
      out.push_back('\0');
      put(out, &nv, 8), put(out, m.vertices.data(), nv * sizeof(P3));
      put(out, &nt, 8), put(out, m.triangles.data(), nt * sizeof(m.triangles[0]));
    } catch (const std::exception& e) {
      out = std::string(1, '\1') + e.what();
    }
    ::_exit(write_all(fd[1], out) ? 0 : 1);
  }
  ::close(fd[1]);
  // Some malformed files (a PLY with garbage after its header) send Assimp into an endless loop:
  // the child gets the timeout, then is killed.
  std::error_code ec;
  const double bytes = double(std::filesystem::file_size(path, ec));
  const double limit = g_timeout_s + (ec ? 0.0 : bytes / 5e6);  // and 1 s per 5 MB
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(limit);
  std::string in;
  char buf[1 << 16];
  bool timed_out = false;
  for (;;) {
    const double left = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0) {
      timed_out = true;
      break;
    }
    pollfd pfd{fd[0], POLLIN, 0};
    const int ready = ::poll(&pfd, 1, int(std::min(left * 1000, 1000.0)) + 1);
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) continue;
    const ssize_t r = ::read(fd[0], buf, sizeof buf);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) break;
    in.append(buf, size_t(r));
  }
  ::close(fd[0]);
  if (timed_out) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (timed_out)
    throw MeshError("Assimp did not finish reading the file in " + std::to_string(int(limit)) +
                    " s; the file is malformed (or set a longer limit)");
  if (WIFSIGNALED(status))
    throw MeshError("Assimp stopped on this file (signal " + std::to_string(WTERMSIG(status)) +
                    ": one of its internal checks failed); the file is malformed or truncated");
  if (in.empty() || !WIFEXITED(status) || WEXITSTATUS(status) != 0) throw MeshError("the reading process failed");
  if (in[0] == '\1') throw MeshError(in.substr(1));
  TriangleMesh m;
  size_t at = 1;
  auto get = [&](void* p, size_t n) {
    if (at + n > in.size()) throw MeshError("the reading process sent a short answer");
    std::memcpy(p, in.data() + at, n);
    at += n;
  };
  uint64_t nv = 0, nt = 0;
  get(&nv, 8);
  if (nv > in.size()) throw MeshError("the reading process sent a short answer");
  m.vertices.resize(nv);
  get(m.vertices.data(), nv * sizeof(P3));
  get(&nt, 8);
  if (nt > in.size()) throw MeshError("the reading process sent a short answer");
  m.triangles.resize(nt);
  get(m.triangles.data(), nt * sizeof(m.triangles[0]));
  return m;
}

#else

TriangleMesh read_assimp(const std::string&) {
  throw MeshError("this gridsph was built without Assimp, so it cannot read meshes "
                  "(apt-get install libassimp-dev, then configure again; height maps, .asc, need no Assimp)");
}

#endif

}  // namespace

void set_mesh_read_timeout(double seconds) {
#if GRIDSPH_HAVE_ASSIMP
  g_timeout_s = seconds;
#else
  (void)seconds;
#endif
}

#if GRIDSPH_HAVE_ASSIMP
bool mesh_reading_available() { return true; }
#else
bool mesh_reading_available() { return false; }
#endif

}  // namespace gridsph::geometry
