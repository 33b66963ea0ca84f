#pragma once
// The seam for CUDA-OpenGL interop (not implemented: the CUDA backend lives in src/cuda).
//
// Today every frame takes the host path: Solver::snapshot() (on CUDA a device-to-host copy into
// the solver's staging arrays), LiveView::submit() copies it into the back buffer, and the
// window thread fills the vertex buffer with fill_vertices() and glBufferSubData. With interop,
// the same vertex buffer (layout of vertex_fill.hpp: 4 floats per particle, fluid first) would
// be written on the device instead:
//   1. the window thread, its context current, hands the renderer's buffer (ParticleRenderer::
//      reserve()) to attach(), which registers it (cudaGraphicsGLRegisterBuffer, write-discard);
//   2. the solver thread, where LiveView::wants_frame() says so, copies its particle arrays
//      device to device into a staging buffer of its own (the device-side back buffer; a
//      cudaMemcpyAsync on its stream and an event, so the solver never waits);
//   3. the window thread, at its next frame, calls write_vertices(): it maps the buffer
//      (cudaGraphicsMapResources), runs one kernel that turns the staged frame into vertices
//      (positions minus the origin in float, the field value), unmaps, and reports the counts
//      and the range; the renderer then draws with ParticleRenderer::set_counts().
// A backend offers this by implementing DeviceFrameSource; where it does not (the CPU backend,
// or a device without interop), the host path stays.
#include <cstddef>

#include "model/run_observer.hpp"
#include "view/colormap.hpp"

namespace gridsph::view {

struct DeviceFrameInfo {
  size_t n_fluid = 0, n_boundary = 0;
  FieldRange range;
  LiveStats stats;
};

class DeviceFrameSource {
 public:
  virtual ~DeviceFrameSource() = default;
  // Window thread, GL context current: the buffer to write into and its size in bytes.
  virtual void attach(unsigned gl_buffer, size_t capacity_bytes) = 0;
  // Solver thread: stage the current state on the device (device to device, asynchronous).
  virtual void stage(const LiveStats& st) = 0;
  // Window thread: if a newer frame is staged, write its vertices and return true.
  virtual bool write_vertices(ColorField f, const double origin[3], DeviceFrameInfo& info) = 0;
  // Window thread, before the buffer is deleted.
  virtual void detach() = 0;
};

}  // namespace gridsph::view
