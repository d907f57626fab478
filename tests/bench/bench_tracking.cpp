// BTM: one EllipseBodyTracker::update (scan → points → distance image → particle filters → track
// manager) for one and two people. The URG-04LX scans at 10 Hz (A6): budget 100 ms per scan.
#include <benchmark/benchmark.h>

#include <vector>

#include "eyecontact/tracking/ellipse_body_tracker.hpp"
#include "test_support/counting_new.hpp"
#include "test_support/scan_synth.hpp"

namespace {

using eyecontact::BodySet;
using eyecontact::BodyTrackerParams;
using eyecontact::EllipseBodyTracker;
using eyecontact::LaserScan;
using eyecontact::test::ScanSynth;
using eyecontact::test::SynthBody;

void BM_TrackerUpdate(benchmark::State& state) {
  const auto people = static_cast<int>(state.range(0));
  BodyTrackerParams p;
  p.particles = static_cast<int>(state.range(1));
  EllipseBodyTracker tracker(p);
  ScanSynth synth(p.laser_pose, eyecontact::test::SynthRoom{}, 1);
  std::vector<SynthBody> bodies{{1.5, -0.4, 3.0}, {2.3, 0.6, -2.8}};
  bodies.resize(static_cast<std::size_t>(people));
  // A ring of pre-synthesised scans so the benchmark measures the tracker only.
  std::vector<LaserScan> scans;
  for (std::uint32_t k = 0; k < 64; ++k) scans.push_back(synth.scan(bodies, k));
  BodySet out;
  for (std::size_t k = 0; k < 10; ++k) tracker.update(scans[k], out);  // births
  if (out.count != people) state.SkipWithError("tracks not born");
  std::size_t k = 10;
  std::uint32_t seq = 10;
  for (auto _ : state) {
    LaserScan& s = scans[k % scans.size()];
    s.stamp = std::chrono::milliseconds(100) * seq++;  // time keeps moving forward
    tracker.update(s, out);
    benchmark::DoNotOptimize(out);
    ++k;
  }
  state.counters["bodies"] = out.count;
}

// Issue 4's figure: one filter update of one person on a full 682-point scan, at 250, 1000 and
// 4000 particles, and the heap allocations it makes (must be 0).
void BM_FilterUpdate(benchmark::State& state) {
  using eyecontact::test_support::g_allocations;
  using eyecontact::test_support::t_counting;
  BodyTrackerParams p;
  p.particles = static_cast<int>(state.range(0));
  EllipseBodyTracker tracker(p);
  ScanSynth synth(p.laser_pose, eyecontact::test::SynthRoom{}, 1);
  const std::vector<SynthBody> bodies{{1.5, -0.4, 3.0}};
  std::vector<LaserScan> scans;
  for (std::uint32_t k = 0; k < 64; ++k) scans.push_back(synth.scan(bodies, k));
  BodySet out;
  for (std::size_t k = 0; k < 10; ++k) tracker.update(scans[k], out);
  if (out.count != 1) state.SkipWithError("track not born");
  std::size_t k = 10;
  std::uint32_t seq = 10;
  const std::uint64_t allocs_before = g_allocations.load();
  t_counting = true;
  for (auto _ : state) {
    LaserScan& s = scans[k % scans.size()];
    s.stamp = std::chrono::milliseconds(100) * seq++;
    tracker.update(s, out);
    benchmark::DoNotOptimize(out);
    ++k;
  }
  t_counting = false;
  state.counters["allocs_per_update"] = benchmark::Counter(
      static_cast<double>(g_allocations.load() - allocs_before) /
      static_cast<double>(state.iterations()));
  state.counters["scan_points"] = static_cast<double>(scans[0].count);
}
BENCHMARK(BM_FilterUpdate)->ArgName("particles")->Arg(250)->Arg(1000)->Arg(4000)->Unit(
    benchmark::kMicrosecond);
BENCHMARK(BM_TrackerUpdate)
    ->ArgNames({"people", "particles"})
    ->Args({1, 600})
    ->Args({2, 600})
    ->Args({2, 1000})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
