#pragma once
// PhaseClock of the CUDA backend: each mark records an event on the solver's stream, and the
// time between two events is read only when the totals are asked for (or when many marks are
// pending), so that timing never makes the host wait for the GPU.
#include <cuda_runtime.h>

#include <utility>
#include <vector>

#include "cuda/device_buffer.cuh"
#include "particles/phase_clock.hpp"

namespace gridsph::cuda_detail {

class EventPhaseClock final : public PhaseClock {
 public:
  explicit EventPhaseClock(cudaStream_t stream) : stream_(stream) {}
  ~EventPhaseClock() override {
    for (auto& p : pending_) {
      free_.push_back(p.from);
      free_.push_back(p.to);
    }
    if (last_) free_.push_back(last_);
    for (cudaEvent_t e : free_) cudaEventDestroy(e);
  }
  EventPhaseClock(const EventPhaseClock&) = delete;
  EventPhaseClock& operator=(const EventPhaseClock&) = delete;

  void start() override {
    if (pending_.size() > 64) collect();
    release(last_);
    last_ = record();
  }
  void mark(Phase p) override {
    pending_.push_back(Span{p, last_, record()});
    // The next span starts here too; each span owns its two events, so a second one is recorded
    // at the same point of the stream.
    last_ = record();
  }
  PhaseTimes totals() override {
    collect();
    return t_;
  }
  void reset() override {
    collect();
    t_ = PhaseTimes{};
  }

 private:
  struct Span {
    Phase phase;
    cudaEvent_t from, to;
  };
  cudaEvent_t take() {
    if (!free_.empty()) {
      cudaEvent_t e = free_.back();
      free_.pop_back();
      return e;
    }
    cudaEvent_t e = nullptr;
    GRIDSPH_CUDA_CHECK(cudaEventCreate(&e));
    return e;
  }
  cudaEvent_t record() {
    cudaEvent_t e = take();
    GRIDSPH_CUDA_CHECK(cudaEventRecord(e, stream_));
    return e;
  }
  void release(cudaEvent_t& e) {
    if (e) free_.push_back(e);
    e = nullptr;
  }
  void collect() {
    for (auto& s : pending_) {
      GRIDSPH_CUDA_CHECK(cudaEventSynchronize(s.to));
      float ms = 0;
      GRIDSPH_CUDA_CHECK(cudaEventElapsedTime(&ms, s.from, s.to));
      phase_slot(t_, s.phase) += 1e-3 * double(ms);
      free_.push_back(s.from);
      free_.push_back(s.to);
    }
    pending_.clear();
  }

  cudaStream_t stream_;
  cudaEvent_t last_ = nullptr;
  std::vector<Span> pending_;
  std::vector<cudaEvent_t> free_;
  PhaseTimes t_;
};

}  // namespace gridsph::cuda_detail
