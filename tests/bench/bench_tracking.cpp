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
  if (state.range(1) > 0) p.particles = static_cast<int>(state.range(1));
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
  long in_use = 0;
  for (auto _ : state) {
    LaserScan& s = scans[k % scans.size()];
    s.stamp = std::chrono::milliseconds(100) * seq++;  // time keeps moving forward
    tracker.update(s, out);
    benchmark::DoNotOptimize(out);
    for (const eyecontact::TrackStatus& st : tracker.status()) in_use += st.step.particles;
    ++k;
  }
  state.counters["bodies"] = out.count;
  state.counters["particles_in_use"] = benchmark::Counter(
      static_cast<double>(in_use) / static_cast<double>(state.iterations() * people));
}

// One filter update of one person on a full 682-point scan at a fixed particle count (250, 1000,
// 4000: min_particles = particles, so KLD-sampling keeps it), and the heap allocations it makes
// (must be 0). BM_TrackerUpdate runs the default configuration, whose count adapts.
void BM_FilterUpdate(benchmark::State& state) {
  using eyecontact::test_support::g_allocations;
  using eyecontact::test_support::t_counting;
  BodyTrackerParams p;
  p.particles = static_cast<int>(state.range(0));
  p.min_particles = p.particles;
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
    ->ArgNames({"people", "max_particles"})  // 0: the default (body.particles)
    ->Args({1, 0})
    ->Args({2, 0})
    ->Args({2, 1000})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
