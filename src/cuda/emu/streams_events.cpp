// Streams and events of the emulated device: work runs inside the call that enqueues it, so a
// stream only has to exist, and an event records the steady-clock time of its cudaEventRecord.
#include <mutex>

#include "device_state.hpp"

using gridsph_emu::detail::Device;
using gridsph_emu::detail::device;
using gridsph_emu::detail::fail;

namespace {

bool live_event(Device& d, cudaEvent_t e) { return e != nullptr && d.events.count(e) > 0; }

cudaError_t bad_event(const char* op, cudaEvent_t e) {
  return fail(cudaErrorInvalidResourceHandle, op, "event %p is not a live event (never created, or destroyed)",
              static_cast<void*>(e));
}

}  // namespace

// ---- streams ---------------------------------------------------------------------------------

cudaError_t cudaStreamCreate(cudaStream_t* pStream) { return cudaStreamCreateWithFlags(pStream, cudaStreamDefault); }

cudaError_t cudaStreamCreateWithFlags(cudaStream_t* pStream, unsigned int flags) {
  if (pStream == nullptr) return fail(cudaErrorInvalidValue, "cudaStreamCreateWithFlags", "pStream is null");
  if (flags & ~unsigned(cudaStreamNonBlocking))
    return fail(cudaErrorInvalidValue, "cudaStreamCreateWithFlags", "flags 0x%x are not stream flags", flags);
  Device& d = device();
  std::lock_guard lock(d.mutex);
  *pStream = new CUstream_st{flags};
  d.streams.insert(*pStream);
  return cudaSuccess;
}

cudaError_t cudaStreamDestroy(cudaStream_t stream) {
  Device& d = device();
  std::lock_guard lock(d.mutex);
  if (d.streams.erase(stream) == 0)
    return fail(cudaErrorInvalidResourceHandle, "cudaStreamDestroy", "stream %p is not a live stream created here",
                static_cast<void*>(stream));
  delete stream;
  return cudaSuccess;
}

cudaError_t cudaStreamSynchronize(cudaStream_t stream) {
  return gridsph_emu::detail::check_stream("cudaStreamSynchronize", stream);
}

// Work runs inside the call that enqueues it, so whatever the event marks is done already.
cudaError_t cudaStreamWaitEvent(cudaStream_t stream, cudaEvent_t event, unsigned int flags) {
  const char* op = "cudaStreamWaitEvent";
  Device& d = device();
  std::lock_guard lock(d.mutex);
  if (!live_event(d, event)) return bad_event(op, event);
  if (flags != 0) return fail(cudaErrorInvalidValue, op, "flags 0x%x: only 0 is supported", flags);
  return gridsph_emu::detail::check_stream(op, stream);
}

// ---- events ----------------------------------------------------------------------------------

cudaError_t cudaEventCreate(cudaEvent_t* event) { return cudaEventCreateWithFlags(event, cudaEventDefault); }

cudaError_t cudaEventCreateWithFlags(cudaEvent_t* event, unsigned int flags) {
  if (event == nullptr) return fail(cudaErrorInvalidValue, "cudaEventCreateWithFlags", "event is null");
  if (flags & ~unsigned(cudaEventBlockingSync | cudaEventDisableTiming))
    return fail(cudaErrorInvalidValue, "cudaEventCreateWithFlags", "flags 0x%x are not supported event flags", flags);
  Device& d = device();
  std::lock_guard lock(d.mutex);
  *event = new CUevent_st{flags};
  d.events.insert(*event);
  return cudaSuccess;
}

cudaError_t cudaEventDestroy(cudaEvent_t event) {
  Device& d = device();
  std::lock_guard lock(d.mutex);
  if (d.events.erase(event) == 0) return bad_event("cudaEventDestroy", event);
  delete event;
  return cudaSuccess;
}

cudaError_t cudaEventRecord(cudaEvent_t event, cudaStream_t stream) {
  Device& d = device();
  std::lock_guard lock(d.mutex);
  if (!live_event(d, event)) return bad_event("cudaEventRecord", event);
  if (const cudaError_t e = gridsph_emu::detail::check_stream("cudaEventRecord", stream); e != cudaSuccess) return e;
  event->recorded = true;
  event->time = std::chrono::steady_clock::now();  // the work before it is done: this is its end
  return cudaSuccess;
}

cudaError_t cudaEventSynchronize(cudaEvent_t event) {
  Device& d = device();
  std::lock_guard lock(d.mutex);
  if (!live_event(d, event)) return bad_event("cudaEventSynchronize", event);
  return cudaSuccess;
}

cudaError_t cudaEventElapsedTime(float* ms, cudaEvent_t start, cudaEvent_t end) {
  const char* op = "cudaEventElapsedTime";
  if (ms == nullptr) return fail(cudaErrorInvalidValue, op, "ms is null");
  Device& d = device();
  std::lock_guard lock(d.mutex);
  for (cudaEvent_t e : {start, end}) {
    if (!live_event(d, e)) return bad_event(op, e);
    if (e->flags & cudaEventDisableTiming)
      return fail(cudaErrorInvalidResourceHandle, op, "event %p was created with cudaEventDisableTiming",
                  static_cast<void*>(e));
    if (!e->recorded)
      return fail(cudaErrorInvalidResourceHandle, op, "event %p was never recorded", static_cast<void*>(e));
  }
  *ms = std::chrono::duration<float, std::milli>(end->time - start->time).count();
  return cudaSuccess;
}
