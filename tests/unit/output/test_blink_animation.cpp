// BlinkAnimation and EyeAnimator: the paper's blink frames in order, ~1 blink/s for ~3 s
// (paper §4.3 Figs. 5(b)–(d), Table 1, §6.4), on plain numbers — no clock, no thread.
#include <gtest/gtest.h>

#include <vector>

#include "eyecontact/output/blink_animation.hpp"
#include "eyecontact/output/eye_animator.hpp"

namespace eyecontact::output {
namespace {

using F = BlinkFrame;

Nanos at_frame(int k, double fps = 30.0) { return from_seconds(k / fps); }

// The frames at 30 Hz, with runs of equal frames collapsed: (frame, first index, run length).
struct FrameRun {
  F frame;
  int first;
  int length;
};
std::vector<FrameRun> runs(const BlinkAnimation& a, int frames) {
  std::vector<FrameRun> out;
  for (int k = 0; k < frames; ++k) {
    const F f = a.frame_at(at_frame(k));
    if (out.empty() || out.back().frame != f) out.push_back({f, k, 0});
    ++out.back().length;
  }
  return out;
}

TEST(BlinkAnimation, DefaultIsThreeBlinksOfThePapersFramesInOrder) {
  const BlinkAnimation a;
  EXPECT_EQ(a.blink_count(), 3);
  const auto r = runs(a, 4 * 30);  // 4 s: the 3 s action and one second after
  const std::vector<F> expected{F::kPartiallyClosed, F::kClosed, F::kPartiallyOpen, F::kOpen,
                                F::kPartiallyClosed, F::kClosed, F::kPartiallyOpen, F::kOpen,
                                F::kPartiallyClosed, F::kClosed, F::kPartiallyOpen, F::kOpen};
  ASSERT_EQ(r.size(), expected.size());
  for (std::size_t i = 0; i < r.size(); ++i) EXPECT_EQ(r[i].frame, expected[i]) << i;
  // Each phase is 0.1 s: three frames at 30 Hz.
  for (std::size_t i = 0; i < r.size(); ++i)
    if (r[i].frame != F::kOpen) {
      EXPECT_EQ(r[i].length, 3) << i;
    }
  // Blinks start at 0, 1 and 2 s: one blink per second.
  EXPECT_EQ(r[0].first, 0);
  EXPECT_EQ(r[4].first, 30);
  EXPECT_EQ(r[8].first, 60);
  // After the action the eyes stay open.
  EXPECT_EQ(r.back().frame, F::kOpen);
  EXPECT_GE(r.back().length, 30 + 21);
}

TEST(BlinkAnimation, ClosurePerFrame) {
  const BlinkAnimation a;
  EXPECT_DOUBLE_EQ(a.closure_of(F::kOpen), 0.0);
  EXPECT_DOUBLE_EQ(a.closure_of(F::kClosed), 1.0);
  EXPECT_GT(a.closure_of(F::kPartiallyClosed), 0.2);
  EXPECT_LT(a.closure_of(F::kPartiallyClosed), 0.8);
  EXPECT_GT(a.closure_of(F::kPartiallyOpen), 0.2);
  EXPECT_LT(a.closure_of(F::kPartiallyOpen), 0.8);
  EXPECT_DOUBLE_EQ(a.closure_at(from_seconds(0.15)), 1.0);
  EXPECT_DOUBLE_EQ(a.closure_at(from_seconds(0.5)), 0.0);
}

TEST(BlinkAnimation, OpenBeforeStartAndAfterTheEnd) {
  const BlinkAnimation a;
  EXPECT_EQ(a.frame_at(from_seconds(-0.05)), F::kOpen);
  EXPECT_FALSE(a.finished(from_seconds(2.99)));
  EXPECT_TRUE(a.finished(from_seconds(3.0)));
  EXPECT_EQ(a.frame_at(from_seconds(3.05)), F::kOpen);  // would be a 4th blink's first frame
}

TEST(BlinkAnimation, RateAndDurationAreParameters) {
  BlinkParams p;
  p.rate_hz = 2.0;
  p.duration_s = 3.0;
  const BlinkAnimation a(p);
  EXPECT_EQ(a.blink_count(), 6);
  int starts = 0;
  for (const FrameRun& r : runs(a, 4 * 30)) starts += r.frame == F::kPartiallyClosed;
  EXPECT_EQ(starts, 6);

  p.rate_hz = 1.0;
  p.duration_s = 0.2;  // cut short: partially closed, closed, then open
  const BlinkAnimation b(p);
  EXPECT_EQ(b.blink_count(), 1);
  EXPECT_EQ(b.frame_at(from_seconds(0.05)), F::kPartiallyClosed);
  EXPECT_EQ(b.frame_at(from_seconds(0.15)), F::kClosed);
  EXPECT_EQ(b.frame_at(from_seconds(0.25)), F::kOpen);
}

TEST(BlinkAnimation, FastRatesStillOpenBetweenBlinks) {
  BlinkParams p;
  p.rate_hz = 5.0;  // period 0.2 s < three 0.1 s phases: phases shrink to a quarter period
  const BlinkAnimation a(p);
  EXPECT_EQ(a.frame_at(from_seconds(0.19)), F::kOpen);
  EXPECT_EQ(a.frame_at(from_seconds(0.01)), F::kPartiallyClosed);
}

TEST(BlinkAnimation, RejectsNonsense) {
  BlinkParams p;
  p.rate_hz = 0.0;
  EXPECT_THROW(BlinkAnimation{p}, std::invalid_argument);
}

TEST(EyeAnimator, BlinkRunsFromTheCommandStampAndEnds) {
  EyeAnimator a;
  EyeCommand c;
  c.gaze_pan_rad = 0.3;
  c.gaze_tilt_rad = -0.1;
  a.apply(c);
  EyePose p = a.pose_at(from_seconds(1.0));
  EXPECT_DOUBLE_EQ(p.gaze_pan_rad, 0.3);
  EXPECT_DOUBLE_EQ(p.gaze_tilt_rad, -0.1);
  EXPECT_DOUBLE_EQ(p.closure, 0.0);

  c.blink = true;
  c.blink_seq = 7;
  c.stamp = from_seconds(10.0);
  a.apply(c);
  EXPECT_TRUE(a.blinking());
  EXPECT_DOUBLE_EQ(a.pose_at(from_seconds(10.15)).closure, 1.0);
  // Gaze updates during the same BLINK keep its timeline.
  c.gaze_pan_rad = -0.2;
  c.stamp = from_seconds(11.0);
  a.apply(c);
  EXPECT_DOUBLE_EQ(a.pose_at(from_seconds(11.15)).closure, 1.0);  // 1.15 s into the action
  EXPECT_DOUBLE_EQ(a.pose_at(from_seconds(11.15)).gaze_pan_rad, -0.2);
  EXPECT_DOUBLE_EQ(a.pose_at(from_seconds(12.5)).closure, 0.0);
  EXPECT_TRUE(a.blinking());
  EXPECT_DOUBLE_EQ(a.pose_at(from_seconds(13.0)).closure, 0.0);
  EXPECT_FALSE(a.blinking());  // 3 s after 10.0
  EXPECT_EQ(a.blinks_started(), 1u);
  // The same seq again does not restart a finished action.
  a.apply(c);
  EXPECT_FALSE(a.blinking());
}

TEST(EyeAnimator, StopOpensAtOnceAndANewSeqRestarts) {
  EyeAnimator a;
  EyeCommand c;
  c.blink = true;
  c.blink_seq = 1;
  a.apply(c);
  EXPECT_DOUBLE_EQ(a.pose_at(from_seconds(0.15)).closure, 1.0);
  c.blink = false;
  a.apply(c);
  EXPECT_DOUBLE_EQ(a.pose_at(from_seconds(0.16)).closure, 0.0);
  c.blink = true;
  c.blink_seq = 2;
  c.stamp = from_seconds(5.0);
  c.blink_duration_s = 1.0;  // one blink only
  a.apply(c);
  EXPECT_DOUBLE_EQ(a.pose_at(from_seconds(5.15)).closure, 1.0);
  EXPECT_DOUBLE_EQ(a.pose_at(from_seconds(6.15)).closure, 0.0);
  EXPECT_FALSE(a.blinking());
  EXPECT_EQ(a.blinks_started(), 2u);
}

}  // namespace
}  // namespace eyecontact::output
