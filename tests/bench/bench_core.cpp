// eyecontact-bench: the real-time primitives and the empty tick, measured.
//   build/release/tests/bench/eyecontact-bench [--benchmark_filter=...]

#include <benchmark/benchmark.h>

#include <atomic>
#include <thread>

#include "eyecontact/core/clock.hpp"
#include "eyecontact/core/latest_box.hpp"
#include "eyecontact/core/observations.hpp"
#include "eyecontact/core/record.hpp"
#include "eyecontact/core/record_writer.hpp"
#include "eyecontact/core/spsc_queue.hpp"
#include "eyecontact/runtime/pipeline.hpp"
#include "eyecontact/runtime/session.hpp"

namespace eyecontact {
namespace {

// One-way hand-off latency between two threads: a ping-pong through two SPSC queues; each
// iteration is one round trip (two hand-offs). Reported per iteration.
void BM_SpscRoundTrip(benchmark::State& state) {
  SpscQueue<std::uint64_t> ping(64), pong(64);
  std::atomic<bool> stop{false};
  std::thread echo([&] {
    std::uint64_t v;
    while (!stop.load(std::memory_order_relaxed)) {
      if (ping.try_pop(v)) {
        while (!pong.try_push(v)) {
        }
      }
    }
  });
  std::uint64_t i = 0, v = 0;
  for (auto _ : state) {
    while (!ping.try_push(++i)) {
    }
    while (!pong.try_pop(v)) {
    }
    benchmark::DoNotOptimize(v);
  }
  stop.store(true);
  echo.join();
  state.SetLabel("two hand-offs per iteration");
}
BENCHMARK(BM_SpscRoundTrip)->UseRealTime();

// Push + pop of a full laser scan (1.5 KiB) on one thread: the copy cost of the scan queue.
void BM_SpscScanPushPop(benchmark::State& state) {
  SpscQueue<LaserScan> q(8);
  LaserScan in, out;
  for (auto _ : state) {
    q.try_push(in);
    q.try_pop(out);
    benchmark::DoNotOptimize(out);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(sizeof(LaserScan)));
}
BENCHMARK(BM_SpscScanPushPop);

void BM_LatestBoxPublishTake(benchmark::State& state) {
  LatestBox<BodySet> box;
  BodySet in, out;
  for (auto _ : state) {
    box.publish(in);
    box.take(out);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_LatestBoxPublishTake);

// Building a typical record on the stack (no heap).
void BM_RecordBuildState(benchmark::State& state) {
  double t = 0;
  for (auto _ : state) {
    Record r(t += 0.033, "situation");
    r.field("situation", "NPFOV").field("alpha_deg", 34.5678, 2).field("beta_deg", -3.2, 2)
        .field("theta_deg", 12.0, 2);
    benchmark::DoNotOptimize(r.line());
  }
}
BENCHMARK(BM_RecordBuildState);

// RecordWriter::submit (the producer's cost: a copy into the lock-free queue + a doorbell ring);
// the writer thread appends to /dev/null.
void BM_RecordSubmit(benchmark::State& state) {
  SteadyClock clock;
  RecordWriter w({"/dev/null", 4096, std::chrono::seconds(1)}, clock, clock.now());
  w.start();
  Record r(1.0, "state");
  r.field("from", "OBSERVE").field("to", "ACT");
  std::uint64_t n = 0;
  for (auto _ : state) {
    if (!w.submit(r)) {
      state.SkipWithError("queue full");
      break;
    }
    if (++n % 1024 == 0) {
      // Let the writer catch up outside the measurement: the tick's rate is 30 Hz, not 10 MHz.
      state.PauseTiming();
      while (w.stats().written < n) std::this_thread::yield();
      state.ResumeTiming();
    }
  }
  w.stop();
}
BENCHMARK(BM_RecordSubmit)->UseRealTime();

// The central tick with nothing plugged in: lockstep step of the five stages, then the session's
// read -> update -> write. The floor every later module adds to.
void BM_EmptyTick(benchmark::State& state) {
  VirtualClock clock;
  Pipeline pipeline(QueueConfig{}, Components{}, clock);
  class NullSink final : public RecordSink {
   public:
    bool submit(Record&) override { return true; }
  } sink;
  SessionInfo info;
  info.duration = std::chrono::hours(1000);
  Session session(info, pipeline.channels(), sink, clock.now());
  for (auto _ : state) {
    const Nanos now = clock.now();
    pipeline.step_all(now);
    session.read(now);
    session.update(now);
    session.write(now);
    clock.advance_by(std::chrono::nanoseconds(33'333'333));
  }
}
BENCHMARK(BM_EmptyTick);

}  // namespace
}  // namespace eyecontact
