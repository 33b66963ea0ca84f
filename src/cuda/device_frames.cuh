#pragma once
// CudaFrameSource<P, D>: the CUDA backend's frames for the live view, kept on the device
// (model/device_frames.hpp says the protocol). The loop's thread stages the particles a picture
// needs into one of three slots with one kernel on the solver's stream; the window thread orders
// the newest slot by id (a radix sort), maps the view's GL buffer (cuda/gl_buffer_link.hpp) and
// writes the vertices and the colouring's range with kernels of its own stream. Each vertex is
// what view/vertex_fill.cpp writes on the host path, computed the same way: the position through
// the policy's to_double minus the view origin, cast to float; the value |v|, p or rho in double,
// cast to float. Included by cuda_solver_impl.cuh.
#include <cuda_runtime.h>

#include <cub/device/device_radix_sort.cuh>
#include <cub/device/device_reduce.cuh>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <utility>

#include "core/grid_frame.hpp"
#include "core/particle_view.hpp"
#include "core/strided_index.hpp"
#include "cuda/cuda_kernels.cuh"
#include "cuda/device_buffer.cuh"
#include "cuda/gl_buffer_link.hpp"
#include "cuda/launch.cuh"
#include "model/device_frames.hpp"

namespace gridsph::cuda_detail {
namespace {

constexpr int kVertexFloats = 4;  // view/vertex_fill.hpp's kFloatsPerVertex
constexpr int kFrameValues = 3;   // speed, pressure, density (VertexValue's order)

// What a picture needs of one fluid particle, staged: absolute position, the three colourings,
// the id that orders it.
struct StagedFrame {
  double* pos;   // 3 per particle
  float* value;  // kFrameValues per particle
  uint32_t* id;
};

template <class P, int D>
__global__ void stage_frame_kernel(FluidView<P, D> f, GridFrame<D> g, StagedFrame out) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= f.n) return;
  const auto xd = P::to_double(P::template load<D>(f.x, f.cell, i), g);
  double u[3] = {0, 0, 0};
  double* pos = out.pos + strided(i, 3);  // 64-bit offsets: 3 * i overflows int from 7.2e8 particles
  float* value = out.value + strided(i, kFrameValues);
  for (int d = 0; d < 3; ++d) pos[d] = d < D ? xd[d] : 0.0;
  for (int d = 0; d < D; ++d) u[d] = double(f.v[d][i]);
  value[0] = float(sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]));
  value[1] = float(double(f.p[i]));
  value[2] = float(double(f.rho[i]));
  out.id[i] = f.id[i];
}

template <class P, int D>
__global__ void stage_boundary_kernel(BoundaryView<P, D> b, GridFrame<D> g, double* pos, uint32_t* id) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= b.n) return;
  const auto xd = P::to_double(P::template load<D>(b.x, b.cell, i), g);
  for (int d = 0; d < 3; ++d) pos[strided(i, 3) + d] = d < D ? xd[d] : 0.0;
  id[i] = b.id[i];
}

struct ViewOrigin {
  double o[3];
};

// Vertex k <- fluid particle order[k] (id order); lo/hi get its value, +-inf where not finite,
// for the range's reductions.
__global__ void fluid_vertices_kernel(StagedFrame s, const int32_t* order, int n, int which, ViewOrigin origin,
                                      float* verts, float* lo, float* hi) {
  const int k = blockIdx.x * blockDim.x + threadIdx.x;
  if (k >= n) return;
  const int i = order[k];
  float* v = verts + strided(k, kVertexFloats);  // 4 * k overflows int from 5.4e8 particles
  for (int d = 0; d < 3; ++d) v[d] = float(s.pos[strided(i, 3) + d] - origin.o[d]);
  const float val = s.value[strided(i, kFrameValues) + which];
  v[3] = val;
  const bool finite = isfinite(val);
  lo[k] = finite ? val : INFINITY;
  hi[k] = finite ? val : -INFINITY;
}

// Vertex first + k <- boundary particle order[k]; value 0.
__global__ void boundary_vertices_kernel(const double* pos, const int32_t* order, int m, ViewOrigin origin,
                                         float* verts) {
  const int k = blockIdx.x * blockDim.x + threadIdx.x;
  if (k >= m) return;
  const int i = order[k];
  float* v = verts + strided(k, kVertexFloats);
  for (int d = 0; d < 3; ++d) v[d] = float(pos[strided(i, 3) + d] - origin.o[d]);
  v[3] = 0.f;
}

template <class P, int D>
class CudaFrameSource final : public DeviceFrameSource {
 public:
  // live(): the solver's fluid particles as they are now (called on the loop's thread, between
  // steps); the boundary particles never move. solver_stream: where the solver's work runs.
  CudaFrameSource(std::function<FluidView<P, D>()> live, BoundaryView<P, D> boundary, const GridFrame<D>& g,
                  cudaStream_t solver_stream, size_t max_fluid)
      : live_(std::move(live)), boundary_(boundary), g_(g), solver_stream_(solver_stream), cap_(max_fluid) {
    GRIDSPH_CUDA_CHECK(cudaGetDevice(&device_));
    for (Slot& s : slots_) {
      s.pos.resize(3 * cap_);
      s.value.resize(kFrameValues * cap_);
      s.id.resize(cap_);
      GRIDSPH_CUDA_CHECK(cudaEventCreateWithFlags(&s.done, cudaEventDisableTiming));
    }
    back_ = &slots_[0];
    ready_ = &slots_[1];
    front_ = &slots_[2];
  }
  ~CudaFrameSource() override {
    try {
      detach();
    } catch (...) {
    }
    for (Slot& s : slots_)
      if (s.done) cudaEventDestroy(s.done);
  }
  CudaFrameSource(const CudaFrameSource&) = delete;
  CudaFrameSource& operator=(const CudaFrameSource&) = delete;

  size_t max_particles() const override { return cap_ + size_t(boundary_.n); }

  void attach(unsigned gl_buffer, size_t capacity_bytes) override {
    GRIDSPH_CUDA_CHECK(cudaSetDevice(device_));  // the window's thread
    if (capacity_bytes < max_particles() * kVertexFloats * sizeof(float))
      throw std::invalid_argument("device frames: the vertex buffer is too small for the particles");
    link_.attach(gl_buffer);  // throws where interop is not available
    attached_ = true;         // from here on detach() undoes what was done, should the rest throw
    GRIDSPH_CUDA_CHECK(cudaStreamCreateWithFlags(&stream_, cudaStreamNonBlocking));
    // The window's own buffers: the order of a frame, the range's inputs, CUB's temporary.
    const size_t n = std::max<size_t>({cap_, size_t(boundary_.n), 1});
    keys_.resize(n);
    order_.resize(n);
    iota_.resize(n);
    lo_.resize(n);
    hi_.resize(n);
    range_.resize(2);
    keys_sorted_.resize(n);
    launch("frame_iota", iota_kernel, blocks_for(int64_t(n), kBlock), kBlock, stream_, iota_.data(), int(n));
    size_t sort_bytes = 0, min_bytes = 0, max_bytes = 0;
    GRIDSPH_CUDA_CHECK(cub::DeviceRadixSort::SortPairs(nullptr, sort_bytes, keys_.data(), keys_sorted_.data(),
                                                       iota_.data(), order_.data(), int(n), 0, 32, stream_));
    GRIDSPH_CUDA_CHECK(cub::DeviceReduce::Min(nullptr, min_bytes, lo_.data(), range_.data(), int(n), stream_));
    GRIDSPH_CUDA_CHECK(cub::DeviceReduce::Max(nullptr, max_bytes, hi_.data(), range_.data() + 1, int(n), stream_));
    temp_.resize(std::max<size_t>({sort_bytes, min_bytes, max_bytes, 1}));
    if (!pinned_) GRIDSPH_CUDA_CHECK(cudaMallocHost(reinterpret_cast<void**>(&pinned_), 2 * sizeof(float)));
    // The boundary part, in id order, once: its particles never move.
    const int m = boundary_.n;
    bpos_.resize(3 * size_t(std::max(m, 1)));
    border_.resize(size_t(std::max(m, 1)));
    if (m > 0) {
      launch("frame_boundary", stage_boundary_kernel<P, D>, blocks_for(m, kBlock), kBlock, stream_, boundary_, g_,
             bpos_.data(), keys_.data());
      sort_by_id(m, border_);
    }
    GRIDSPH_CUDA_CHECK(cudaStreamSynchronize(stream_));
  }

  void stage(const LiveStats& st) override {
    const FluidView<P, D> f = live_();
    if (size_t(f.n) > cap_) return;  // cannot happen in a single process (particles are only removed)
    Slot* s = back_;
    s->n = f.n;
    s->stats = st;
    if (f.n > 0)
      launch("frame_stage", stage_frame_kernel<P, D>, blocks_for(f.n, kBlock), kBlock, solver_stream_, f, g_,
             StagedFrame{s->pos.data(), s->value.data(), s->id.data()});
    GRIDSPH_CUDA_CHECK(cudaEventRecord(s->done, solver_stream_));
    std::lock_guard lk(m_);
    std::swap(back_, ready_);
    fresh_ = true;
  }

  bool write_vertices(VertexValue which, const double origin[3], bool newest, DeviceFrame& out) override {
    if (!attached_) return false;
    if (newest) {
      std::lock_guard lk(m_);
      if (!fresh_) return false;
      std::swap(ready_, front_);
      fresh_ = false;
    } else if (!written_) {
      return false;
    }
    Slot* s = front_;
    const int n = s->n, m = boundary_.n;
    if (newest) {
      GRIDSPH_CUDA_CHECK(cudaStreamWaitEvent(stream_, s->done, 0));  // the solver's copy is done
      if (n > 0) {
        GRIDSPH_CUDA_CHECK(cudaMemcpyAsync(keys_.data(), s->id.data(), size_t(n) * sizeof(uint32_t),
                                           cudaMemcpyDeviceToDevice, stream_));
        sort_by_id(n, order_);
      }
    }
    size_t bytes = 0;
    float* verts = static_cast<float*>(link_.map(stream_, &bytes));
    if (bytes < (size_t(n) + size_t(m)) * kVertexFloats * sizeof(float)) {
      link_.unmap(stream_);
      throw std::runtime_error("device frames: the mapped vertex buffer is smaller than the frame");
    }
    const ViewOrigin o{{origin[0], origin[1], origin[2]}};
    if (n > 0) {
      launch("frame_fluid_vertices", fluid_vertices_kernel, blocks_for(n, kBlock), kBlock, stream_,
             StagedFrame{s->pos.data(), s->value.data(), s->id.data()}, static_cast<const int32_t*>(order_.data()),
             n, int(which), o, verts, lo_.data(), hi_.data());
      size_t tb = temp_.size();
      GRIDSPH_CUDA_CHECK(cub::DeviceReduce::Min(temp_.data(), tb, lo_.data(), range_.data(), n, stream_));
      tb = temp_.size();
      GRIDSPH_CUDA_CHECK(cub::DeviceReduce::Max(temp_.data(), tb, hi_.data(), range_.data() + 1, n, stream_));
      GRIDSPH_CUDA_CHECK(
          cudaMemcpyAsync(pinned_, range_.data(), 2 * sizeof(float), cudaMemcpyDeviceToHost, stream_));
    }
    if (m > 0)
      launch("frame_boundary_vertices", boundary_vertices_kernel, blocks_for(m, kBlock), kBlock, stream_,
             static_cast<const double*>(bpos_.data()), static_cast<const int32_t*>(border_.data()), m, o,
             verts + size_t(n) * kVertexFloats);
    link_.unmap(stream_);
    GRIDSPH_CUDA_CHECK(cudaStreamSynchronize(stream_));
    out.n_fluid = size_t(n);
    out.n_boundary = size_t(m);
    out.lo = n > 0 ? double(pinned_[0]) : INFINITY;
    out.hi = n > 0 ? double(pinned_[1]) : -INFINITY;
    out.stats = s->stats;
    written_ = true;
    return true;
  }

  void detach() override {
    if (!attached_) return;
    attached_ = false;
    written_ = false;
    if (stream_) cudaStreamSynchronize(stream_);
    link_.detach();
    if (stream_) cudaStreamDestroy(stream_);
    stream_ = nullptr;
    if (pinned_) cudaFreeHost(pinned_);
    pinned_ = nullptr;
  }

 private:
  struct Slot {
    DeviceBuffer<double> pos;
    DeviceBuffer<float> value;
    DeviceBuffer<uint32_t> id;
    cudaEvent_t done = nullptr;  // recorded on the solver's stream after the staging kernel
    int n = 0;
    LiveStats stats;
  };

  // order[0 .. count) <- the indices 0 .. count of keys_[0 .. count) in ascending key order.
  void sort_by_id(int count, DeviceBuffer<int32_t>& order) {
    size_t tb = temp_.size();
    GRIDSPH_CUDA_CHECK(cub::DeviceRadixSort::SortPairs(temp_.data(), tb, keys_.data(), keys_sorted_.data(),
                                                       iota_.data(), order.data(), count, 0, 32, stream_));
  }

  std::function<FluidView<P, D>()> live_;
  BoundaryView<P, D> boundary_;
  GridFrame<D> g_;
  cudaStream_t solver_stream_;
  size_t cap_;
  int device_ = 0;
  Slot slots_[3];
  // the triple buffer: the loop's thread writes *back_, the window's reads *front_ (under m_: the swaps)
  Slot *back_, *ready_, *front_;
  std::mutex m_;
  bool fresh_ = false;
  // the window's thread only
  GlBufferLink link_;
  cudaStream_t stream_ = nullptr;
  bool attached_ = false, written_ = false;
  DeviceBuffer<uint32_t> keys_, keys_sorted_;
  DeviceBuffer<int32_t> order_, iota_, border_;
  DeviceBuffer<double> bpos_;
  DeviceBuffer<float> lo_, hi_, range_;
  DeviceBuffer<unsigned char> temp_;
  float* pinned_ = nullptr;
};

}  // namespace
}  // namespace gridsph::cuda_detail
