#pragma once
// Frames that stay on the device: how a backend whose particles live in GPU memory hands the live
// view (src/view) its frames without a trip through the host (CUDA-OpenGL interop). The view's
// vertex buffer (4 floats per particle: x, y, z minus the view origin, and the value the particle
// is coloured by; fluid first, then boundary, each in id order: view/vertex_fill.hpp's layout) is
// written on the device:
//   1. the window thread, its GL context current, hands its vertex buffer to attach(), which
//      registers it with the device runtime (write-discard) and prepares the fixed boundary part;
//   2. the loop's thread, when the view wants a frame, calls stage(): one kernel on the solver's
//      stream copies what a picture needs (positions in double, the three colourings, ids) into a
//      staging slot on the device, and records an event; nothing waits;
//   3. the window thread, at its next picture, calls write_vertices(): it takes the newest staged
//      frame, orders it by id, maps the GL buffer, writes the vertices and the colouring's range
//      with kernels of its own stream, unmaps, and the renderer draws the buffer as it is;
//   4. detach() before the buffer or the solver goes.
// Staging slots are a triple buffer as on the host path (view/live_view.cpp): neither thread
// waits for the other. The vertices are the host path's to the bit (the same conversions in the
// same order), so a picture does not depend on the path it took.
// No GL header here: a buffer is its GLuint name.
#include <cstddef>

#include "model/run_observer.hpp"

namespace gridsph {

// What the fluid particles are coloured by (the view's ColorField less the distance, which only
// a compare folder has).
enum class VertexValue { speed, pressure, density };

struct DeviceFrame {
  size_t n_fluid = 0, n_boundary = 0;
  // min and max of the finite values over the fluid particles (lo > hi: none finite)
  double lo = 0, hi = 0;
  LiveStats stats;  // what stage() was given
};

class DeviceFrameSource {
 public:
  virtual ~DeviceFrameSource() = default;
  // The particles a frame can hold (the vertex buffer must have room for them).
  virtual size_t max_particles() const = 0;
  // Window thread, GL context current: the buffer to write into and its size in bytes. Throws
  // std::runtime_error with the runtime's reason when interop is not available (a GL context on
  // another GPU or a software renderer, a build without it): the view then takes the host path.
  virtual void attach(unsigned gl_buffer, size_t capacity_bytes) = 0;
  // Loop's thread, between steps: stage the current state on the device (asynchronous).
  virtual void stage(const LiveStats& st) = 0;
  // Window thread: write the vertices of the newest staged frame (newest = false: of the frame
  // written last, e.g. in another colouring). False when there is nothing to write.
  virtual bool write_vertices(VertexValue v, const double origin[3], bool newest, DeviceFrame& out) = 0;
  // Window thread: unregister the buffer (the vertices in it stay).
  virtual void detach() = 0;
};

}  // namespace gridsph
