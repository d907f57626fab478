// What the virtual participant perceives of the robot: only what its devices did. Head motions
// from the PTU's pan and velocity (a turn toward them is HT, a reversal is HS, a turn away is
// nothing), speech from the speaker's report, blinks from the eye display's frames.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "eyecontact/sim/perception.hpp"

namespace eyecontact::sim {
namespace {

using namespace std::chrono_literals;
constexpr Nanos kFrame = 33'333'333ns;  // the camera's 30 Hz

// The head's pan over time (a list of (pan, velocity) per frame), with the participant at
// participant_pan; returns the acting flags of each frame.
std::vector<std::array<bool, 4>> watch(const std::vector<double>& pans_deg, double participant_deg) {
  RobotPerception p;
  std::vector<std::array<bool, 4>> out;
  for (std::size_t i = 0; i < pans_deg.size(); ++i) {
    RobotOutputs o;
    o.now = kFrame * static_cast<std::int64_t>(i);
    o.pan_rad = deg_to_rad(pans_deg[i]);
    const double prev = i == 0 ? pans_deg[0] : pans_deg[i - 1];
    o.pan_velocity_rad_s = deg_to_rad(pans_deg[i] - prev) / to_seconds(kFrame);
    o.participant_pan_rad = deg_to_rad(participant_deg);
    out.push_back(p.perceive(o));
  }
  return out;
}

// A constant-speed move from a to b at speed_deg_s, then `rest` frames still.
void move(std::vector<double>& pans, double a, double b, double speed_deg_s, int rest = 0) {
  const double step = speed_deg_s * to_seconds(kFrame) * (b > a ? 1.0 : -1.0);
  for (double x = a; (b > a) ? x < b : x > b; x += step) pans.push_back(x);
  pans.push_back(b);
  for (int i = 0; i < rest; ++i) pans.push_back(b);
}

int count(const std::vector<std::array<bool, 4>>& frames, int action) {
  int n = 0;
  for (const auto& f : frames) n += f[static_cast<std::size_t>(action)] ? 1 : 0;
  return n;
}

TEST(Perception, AHeadThatDoesNotMoveIsNoStimulus) {
  std::vector<double> pans(90, 0.0);  // 3 s at pan 0, the participant 50° away
  const auto frames = watch(pans, 50.0);
  for (int a = 0; a < 4; ++a) EXPECT_EQ(count(frames, a), 0) << a;
}

TEST(Perception, ATurnTowardTheParticipantIsHtAndNotHs) {
  std::vector<double> pans(5, 0.0);
  move(pans, 0.0, 50.0, 120.0, 15);  // HT at 120°/s onto the participant
  const auto frames = watch(pans, 50.0);
  EXPECT_GE(count(frames, 0), 8);  // HT while it turns (≈ 0.4 s)
  EXPECT_EQ(count(frames, 1), 0);
  EXPECT_FALSE(frames[3][0]);      // not before it moves
  EXPECT_TRUE(frames[7][0]);
}

TEST(Perception, AShakeIsHsFromItsFirstReversalAndNotHt) {
  std::vector<double> pans(5, 50.0);  // facing the participant
  move(pans, 50.0, 80.0, 240.0);
  move(pans, 80.0, 20.0, 240.0);
  move(pans, 20.0, 50.0, 240.0, 15);
  const auto frames = watch(pans, 50.0);
  EXPECT_EQ(count(frames, 0), 0) << "a shake at someone is not a turn toward them";
  EXPECT_GE(count(frames, 1), 10);
  EXPECT_FALSE(frames[6][1]);  // the first swing: no reversal yet
}

TEST(Perception, ATurnAwayIsNothing) {
  std::vector<double> pans(5, 50.0);
  move(pans, 50.0, 0.0, 120.0, 15);  // AWAY
  const auto frames = watch(pans, 50.0);
  for (int a = 0; a < 4; ++a) EXPECT_EQ(count(frames, a), 0) << a;
}

TEST(Perception, SpeechWhileItSoundsBlinksForASpellAfterTheLastClosedFrame) {
  RobotPerception p;
  RobotOutputs o;
  o.speech_sounding = true;
  EXPECT_TRUE(p.perceive(o)[2]);
  o.speech_sounding = false;
  o.now = 100ms;
  EXPECT_FALSE(p.perceive(o)[2]);
  // Eyes: open, then one half-closed frame: blinking for the memory, then not.
  o.now = 200ms;
  EXPECT_FALSE(p.perceive(o)[3]);
  o.now = 300ms;
  o.lid_closure = 0.5;
  EXPECT_TRUE(p.perceive(o)[3]);
  o.lid_closure = 0.0;
  o.now = 300ms + RobotPerception::kBlinkMemory;
  EXPECT_TRUE(p.perceive(o)[3]);
  o.now = 301ms + RobotPerception::kBlinkMemory;
  EXPECT_FALSE(p.perceive(o)[3]);
  // A frame that is only slightly closed is not a blink.
  o.lid_closure = 0.3;
  EXPECT_FALSE(p.perceive(o)[3]);
}

}  // namespace
}  // namespace eyecontact::sim
