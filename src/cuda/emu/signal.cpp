// The SIGSEGV handler: a fault on memory of the emulated device (host code on a device page, or
// anyone on a guard page or a freed allocation) is explained and aborts; device work reaching a
// closed device allocation opens it and goes on; every other fault goes to the handler that was
// installed before (the sanitizers' or the default), so they still work.
#include <signal.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>

#include "device_state.hpp"

namespace gridsph_emu::detail {
namespace {

struct sigaction g_previous;
std::atomic<bool> g_installed{false};

// Formatting without allocation or stdio: only async-signal-safe calls in the handler.
struct Message {
  char buf[768];
  size_t n = 0;
  Message& str(const char* s) {
    while (*s && n + 1 < sizeof buf) buf[n++] = *s++;
    return *this;
  }
  Message& hex(uintptr_t v) {
    char t[2 + 16];
    int k = 0;
    do {
      t[k++] = "0123456789abcdef"[v & 15];
      v >>= 4;
    } while (v);
    str("0x");
    while (k > 0 && n + 1 < sizeof buf) buf[n++] = t[--k];
    return *this;
  }
  Message& dec(size_t v) {
    char t[24];
    int k = 0;
    do {
      t[k++] = char('0' + v % 10);
      v /= 10;
    } while (v);
    while (k > 0 && n + 1 < sizeof buf) buf[n++] = t[--k];
    return *this;
  }
  void write_out() const {
    size_t done = 0;
    while (done < n) {
      const ssize_t w = ::write(2, buf + done, n - done);
      if (w <= 0) break;
      done += size_t(w);
    }
  }
};

[[noreturn]] void explain(uintptr_t addr, const Allocation& a) {
  Message m;
  m.str("gridsph emulated CUDA: ");
  if (t_kernel) m.str("kernel ").str(t_kernel);
  else m.str("host code");
  m.str(" touched ").str(a.freed ? "freed " : "").str(a.kind == MemKind::device ? "device memory" : "pinned memory");
  m.str(" at ").hex(addr).str(" (");
  if (!a.freed && addr >= a.base + a.bytes) m.dec(addr - (a.base + a.bytes)).str(" bytes past the end of the ");
  else if (!a.freed && addr < a.base) m.dec(a.base - addr).str(" bytes before the start of the ");
  m.str("allocation of ").dec(a.bytes).str(" bytes at ").hex(a.base).str(a.freed ? ", freed)\n" : ")\n");
  if (!t_kernel && !a.freed && a.kind == MemKind::device && addr >= a.base && addr < a.base + a.bytes)
    m.str("  device memory is for kernels and the cudaMemcpy/cudaMemset calls; copy it to host memory first\n");
  m.write_out();
  std::abort();
}

void chain(int sig, siginfo_t* info, void* context) {
  if (g_previous.sa_flags & SA_SIGINFO) {
    if (g_previous.sa_sigaction) {
      g_previous.sa_sigaction(sig, info, context);
      return;
    }
  } else if (g_previous.sa_handler != SIG_DFL && g_previous.sa_handler != SIG_IGN) {
    g_previous.sa_handler(sig);
    return;
  }
  // The default action: restore it and raise again; the signal is delivered when this returns.
  struct sigaction dfl = {};
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  sigaction(sig, &dfl, nullptr);
  raise(sig);
}

void on_fault(int sig, siginfo_t* info, void* context) {
  if (info != nullptr && info->si_code > 0) {  // a real fault, not a signal sent by kill()
    const uintptr_t addr = reinterpret_cast<uintptr_t>(info->si_addr);
    Device& d = device();
    if (t_device_work) {
      // Device work (a kernel, a CUB call) holds the device, so the registry is stable: no lock.
      // Touching the data pages of a live device allocation nobody opened is fine: open it and
      // let the access run again.
      if (Allocation* a = find_allocation(addr)) {
        if (!a->freed && a->kind == MemKind::device && addr < a->guard()) {
          open_allocation(*a);
          return;
        }
        explain(addr, *a);
      }
      if (t_kernel) {  // a fault of the kernel's own making: say which kernel, then let it crash
        Message m;
        m.str("gridsph emulated CUDA: kernel ").str(t_kernel).str(" faulted at ").hex(addr);
        m.str(", which is no memory of the emulated device\n").write_out();
      }
    } else {
      // The lock is held by this thread (recursive: fine), by another one for a short operation,
      // or by the thread running a kernel: wait a little, then read without it (the registry
      // does not change while a kernel runs).
      bool locked = d.mutex.try_lock();
      for (int i = 0; i < 100 && !locked; ++i) {
        const timespec pause = {0, 100 * 1000};
        nanosleep(&pause, nullptr);
        locked = d.mutex.try_lock();
      }
      if (const Allocation* a = find_allocation(addr)) explain(addr, *a);
      if (locked) d.mutex.unlock();
    }
  }
  chain(sig, info, context);
}

}  // namespace

void install_fault_handler() {
  bool expected = false;
  if (!g_installed.compare_exchange_strong(expected, true)) return;
  struct sigaction sa = {};
  sa.sa_sigaction = on_fault;
  sa.sa_flags = SA_SIGINFO | SA_ONSTACK;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGSEGV, &sa, &g_previous);
}

}  // namespace gridsph_emu::detail
