// The tracker runs on the particle-filter thread for every scan: after the births it must not
// touch the heap. This binary replaces the global operator new to count allocations while armed.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "test_support/counting_new.hpp"

#include "eyecontact/tracking/ellipse_body_tracker.hpp"
#include "test_support/scan_synth.hpp"

using eyecontact::test::SynthBody;

namespace eyecontact {
namespace {

TEST(BodyTrackerNoAlloc, AnUpdateNeverTouchesTheHeap) {
  // Two people, one passing behind the other (the occlusion path), after the births: every
  // buffer was sized in the constructor.
  using test_support::g_allocations;
  using test_support::t_counting;
  BodyTrackerParams p;
  EllipseBodyTracker tracker(p);
  test::ScanSynth synth(p.laser_pose, test::SynthRoom{}, 9);
  BodySet out;
  std::uint64_t during = 0;
  for (int k = 0; k < 60; ++k) {
    const double s = 0.05 * std::clamp(k - 15, 0, 40);
    const std::vector<SynthBody> bodies{{1.5, -1.0 + s, kPi / 2}, {2.1, 1.0 - s, -kPi / 2}};
    const LaserScan scan = synth.scan(bodies, static_cast<std::uint32_t>(k));
    const std::uint64_t before = g_allocations.load();
    t_counting = true;
    tracker.update(scan, out);
    t_counting = false;
    if (k >= 10) during += g_allocations.load() - before;
  }
  EXPECT_EQ(out.count, 2);
  EXPECT_EQ(during, 0u);
}

}  // namespace
}  // namespace eyecontact
