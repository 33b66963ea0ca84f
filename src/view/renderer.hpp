#pragma once
// OpenGL 3.3 core drawing of the particles: point sprites from one vertex buffer (4 floats per
// particle, vertex_fill.hpp), fluid coloured through a 256-entry colour-map texture, boundary
// in one colour; discs in 2D (diameter 1.5 dx, so that a lattice of spacing dx is covered
// without gaps), shaded spheres of diameter dx in 3D with depth test (boundary particles there
// as beads of kBoundaryBead3d dx, so that the walls do not hide the fluid). And the offscreen target
// every picture is drawn into (then copied to the window, or read back for a PNG).
#include <cstdint>
#include <vector>

#include "view/camera.hpp"
#include "view/colormap.hpp"

namespace gridsph::view {

constexpr double kBoundaryBead3d = 0.3;

struct DrawParams {
  int dim = 2;
  FieldRange range;
  double spacing = 0;  // particle spacing dx [m]
  bool show_boundary = true;
};

class ParticleRenderer {
 public:
  ParticleRenderer();  // needs a current GL 3.3 context
  ~ParticleRenderer();
  ParticleRenderer(const ParticleRenderer&) = delete;
  ParticleRenderer& operator=(const ParticleRenderer&) = delete;

  // Host path: vertices as fill_vertices() made them.
  void upload(const std::vector<float>& verts, size_t n_fluid, size_t n_boundary);
  // Device path (device_frames.hpp): the buffer, grown to hold n particles, and the counts
  // once a device writer has filled it.
  unsigned reserve(size_t n);
  void set_counts(size_t n_fluid, size_t n_boundary);

  void draw(const Camera& cam, const Viewport& vp, const DrawParams& p);
  size_t particles() const { return nf_ + nb_; }

 private:
  unsigned prog_ = 0, vao_ = 0, vbo_ = 0, cmap_ = 0;
  size_t capacity_ = 0, nf_ = 0, nb_ = 0;
  int u_mvp_ = -1, u_mode_ = -1, u_lo_ = -1, u_hi_ = -1, u_size_ = -1, u_persp_ = -1, u_color_ = -1,
      u_cmap_ = -1, u_shade_ = -1;
};

// A framebuffer object with an RGBA8 colour and a depth attachment.
class RenderTarget {
 public:
  RenderTarget() = default;
  ~RenderTarget();
  RenderTarget(const RenderTarget&) = delete;
  RenderTarget& operator=(const RenderTarget&) = delete;
  void resize(int w, int h);
  void bind() const;  // draw into it
  void blit_to_window() const;
  std::vector<uint8_t> read_rgb() const;  // w * h * 3 bytes, rows from the top
  int width() const { return w_; }
  int height() const { return h_; }

 private:
  unsigned fbo_ = 0, color_ = 0, depth_ = 0;
  int w_ = 0, h_ = 0;
};

}  // namespace gridsph::view
