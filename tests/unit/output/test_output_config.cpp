// The config's output section (issue 6): defaults = config/eyecontact.yaml, the simulation's
// overrides, and located errors for bad values.
#include <gtest/gtest.h>

#include "eyecontact/core/config.hpp"
#include "eyecontact/core/embedded_configs.hpp"

namespace eyecontact {
namespace {

TEST(OutputConfig, RobotDefaultsAndSimOverrides) {
  const Config robot = parse_config(std::string(embedded::kRobotYaml), "robot");
  EXPECT_EQ(robot.output.eyes.display, ":0");
  EXPECT_EQ(robot.output.eyes.width_px, 640);
  EXPECT_EQ(robot.output.eyes.height_px, 360);
  EXPECT_DOUBLE_EQ(robot.output.eyes.fps, 30.0);
  EXPECT_TRUE(robot.output.eyes.record_video);
  EXPECT_NEAR(robot.output.eyes.max_eye_turn_rad, kPi / 2, 1e-12);
  EXPECT_DOUBLE_EQ(robot.output.eyes.blink_rate_hz, 1.0);
  EXPECT_DOUBLE_EQ(robot.output.eyes.blink_duration_s, 3.0);
  EXPECT_EQ(robot.output.speech.text, "excuse me");
  EXPECT_EQ(robot.output.speech.voice, "en-us");
  EXPECT_EQ(robot.output.speech.rate_wpm, 150);
  EXPECT_TRUE(robot.output.speech.playback);
  EXPECT_EQ(robot.output.speech.device, "default");
  // The robot file shows the defaults of the output section.
  const OutputConfig d;
  EXPECT_EQ(robot.output.eyes.display, d.eyes.display);
  EXPECT_EQ(robot.output.speech.rate_wpm, d.speech.rate_wpm);
  EXPECT_EQ(robot.output.eyes.mirror, d.eyes.mirror);

  const Config sim = parse_config(std::string(embedded::kSimYaml), "sim");
  EXPECT_EQ(sim.output.eyes.display, "none");
  EXPECT_FALSE(sim.output.eyes.record_video);
  EXPECT_FALSE(sim.output.speech.playback);
  EXPECT_EQ(sim.output.speech.text, "excuse me");
}

TEST(OutputConfig, ValuesAndErrors) {
  const Config c = parse_config(
      "output:\n  eyes: {display: ':1.0', width_px: 1920, height_px: 1080, max_eye_turn_deg: 45}\n"
      "  speech: {text: 'sumimasen', voice: ja, rate_wpm: 120, playback: false}\n",
      "t.yaml");
  EXPECT_EQ(c.output.eyes.display, ":1.0");
  EXPECT_EQ(c.output.eyes.width_px, 1920);
  EXPECT_NEAR(c.output.eyes.max_eye_turn_rad, kPi / 4, 1e-12);
  EXPECT_EQ(c.output.speech.voice, "ja");
  EXPECT_FALSE(c.output.speech.playback);
  try {
    parse_config("output:\n  eyes:\n    display: projector\n    blink_rate_hz: 0\n"
                 "  speech:\n    rate_wpm: 1000\n    txt: hello\n",
                 "bad.yaml");
    FAIL() << "accepted a bad output section";
  } catch (const ConfigError& e) {
    ASSERT_EQ(e.issues().size(), 4u) << e.what();
    EXPECT_EQ(e.issues()[0].key, "output.eyes.display");
    EXPECT_EQ(e.issues()[0].line, 3);
    EXPECT_NE(e.issues()[0].message.find(":0"), std::string::npos);
    EXPECT_EQ(e.issues()[1].key, "output.eyes.blink_rate_hz");
    EXPECT_EQ(e.issues()[2].key, "output.speech.rate_wpm");
    EXPECT_EQ(e.issues()[3].key, "output.speech.txt");
  }
}

}  // namespace
}  // namespace eyecontact
