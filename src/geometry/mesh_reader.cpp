#include "geometry/mesh_reader.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "geometry/height_map.hpp"

#if GRIDSPH_HAVE_ASSIMP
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

bool is_height_map(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext == ".asc";
}

namespace {
TriangleMesh read_assimp(const std::string& path);
}

TriangleMesh read_mesh(const std::string& path, double height_map_depth) {
  if (is_height_map(path)) return height_map_solid(read_esri_ascii(path), height_map_depth);
  return read_assimp(path);
}

namespace {

#if GRIDSPH_HAVE_ASSIMP

TriangleMesh read_assimp(const std::string& path) {
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw MeshError("cannot open the mesh file (missing or unreadable)");
    if (probe.peek() == std::ifstream::traits_type::eof()) throw MeshError("the mesh file is empty (0 bytes)");
  }
  Assimp::Importer importer;
  // Points and lines are dropped (they bound nothing); polygons become triangles. Assimp's own
  // vertex joining is per mesh, so the welding across meshes is done below.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_SortByPType);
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
      for (int j = 0; j < 3; ++j) t[size_t(j)] = vertex(mesh->mVertices[face.mIndices[j]]);
      m.triangles.push_back(t);
    }
  }
  if (m.triangles.empty()) throw MeshError("the mesh file holds no triangle");
  return m;
}

#else

TriangleMesh read_assimp(const std::string&) {
  throw MeshError("this gridsph was built without Assimp, so it cannot read meshes "
                  "(apt-get install libassimp-dev, then configure again; height maps, .asc, need no Assimp)");
}

#endif

}  // namespace

#if GRIDSPH_HAVE_ASSIMP
bool mesh_reading_available() { return true; }
#else
bool mesh_reading_available() { return false; }
#endif

}  // namespace gridsph::geometry
