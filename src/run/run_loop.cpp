#include "run/run_loop.hpp"

#include <atomic>
#include <csignal>

#include "model/run_group.hpp"
#include "run/run_session.hpp"

namespace gridsph {
namespace {

std::atomic<int> g_interrupt{0};

extern "C" void on_signal(int sig) {
  if (g_interrupt.fetch_add(1) > 0) {  // second signal: give up at once
    std::signal(sig, SIG_DFL);
    std::raise(sig);
  }
}

}  // namespace

void install_interrupt_handlers() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

RunResult run_case(const CaseConfig& cfg, const RunOptions& opt) {
  SingleProcess single;
  return run_case(cfg, opt, single);
}

// The whole run at once: the session's passes back to back, stopped by SIGINT/SIGTERM through
// the flag the handlers above raise.
RunResult run_case(const CaseConfig& cfg, const RunOptions& opt, RunGroup& group) {
  RunOptions o = opt;
  o.interrupt = &g_interrupt;
  RunSession session(cfg, o, group);
  g_interrupt = 0;
  while (session.advance()) {
  }
  return session.finish();
}

}  // namespace gridsph
