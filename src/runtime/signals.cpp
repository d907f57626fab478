#include "eyecontact/runtime/signals.hpp"

#include <csignal>

namespace eyecontact {
namespace {
std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free,
              "the signal handler needs lock-free atomics");

// Bits 0-1: 0 none, 1 force-next, 2 abort; bit 2: raised by the console (else a signal).
std::atomic<int> g_override{0};
constexpr int kLevelMask = 0x3;
constexpr int kFromConsole = 0x4;
constexpr int kFromRos2 = 0x8;

void raise_level(int want) {
  int cur = g_override.load(std::memory_order_relaxed);
  while ((cur & kLevelMask) < (want & kLevelMask) &&
         !g_override.compare_exchange_weak(cur, want, std::memory_order_relaxed)) {
  }
}

extern "C" void on_operator_signal(int sig) { raise_level(sig == SIGUSR2 ? 2 : 1); }

extern "C" void on_stop_signal(int sig) {
  g_signal.store(sig, std::memory_order_relaxed);
  g_stop.store(true, std::memory_order_relaxed);
}
}  // namespace

void install_stop_signals() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: the loop's sleep returns at once with EINTR
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
  struct sigaction op {};
  op.sa_handler = on_operator_signal;
  sigemptyset(&op.sa_mask);
  op.sa_flags = SA_RESTART;
  sigaction(SIGUSR1, &op, nullptr);
  sigaction(SIGUSR2, &op, nullptr);
  struct sigaction ign {};
  ign.sa_handler = SIG_IGN;
  sigaction(SIGPIPE, &ign, nullptr);
}

std::atomic<bool>& stop_flag() { return g_stop; }

std::string_view to_string(OverrideSource s) {
  switch (s) {
    case OverrideSource::kConsole: return "console";
    case OverrideSource::kRos2: return "ros2";
    case OverrideSource::kSignal: break;
  }
  return "signal";
}

void raise_operator_override(OperatorOverride op, OverrideSource source) {
  if (op == OperatorOverride::kNone) return;
  raise_level((op == OperatorOverride::kAbort ? 2 : 1) |
              (source == OverrideSource::kConsole ? kFromConsole : 0) |
              (source == OverrideSource::kRos2 ? kFromRos2 : 0));
}

OperatorRequest take_operator_request() {
  const int v = g_override.exchange(0, std::memory_order_relaxed);
  OperatorRequest r;
  r.source = (v & kFromConsole)  ? OverrideSource::kConsole
             : (v & kFromRos2) ? OverrideSource::kRos2
                               : OverrideSource::kSignal;
  switch (v & kLevelMask) {
    case 1: r.op = OperatorOverride::kForceNext; break;
    case 2: r.op = OperatorOverride::kAbort; break;
    default: break;
  }
  return r;
}

OperatorOverride take_operator_override() { return take_operator_request().op; }
int stop_signal() { return g_signal.load(std::memory_order_relaxed); }
void request_stop() { g_stop.store(true, std::memory_order_relaxed); }
void reset_stop() {
  g_stop.store(false);
  g_override.store(0);
  g_signal.store(0);
}

}  // namespace eyecontact
