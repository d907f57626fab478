// SimWorld, the simulated lab's camera thread: a reader that falls behind the clock sees the
// newest frame, as a camera's reader does, while the world keeps its frame rate.
#include <gtest/gtest.h>

#include <chrono>
#include <vector>

#include <nlohmann/json.hpp>

#include "eyecontact/core/embedded_configs.hpp"
#include "eyecontact/sim/lab.hpp"
#include "eyecontact/sim/sim_world.hpp"

namespace eyecontact {
namespace {

using namespace std::chrono_literals;

struct Collect final : RecordSink {
  std::vector<double> t;
  bool submit(Record& r) override {
    t.push_back(nlohmann::json::parse(r.line()).at("t").get<double>());
    return true;
  }
};

TEST(SimWorld, AReaderBehindTheClockSeesTheNewestFrameAndTheWorldKeepsItsRate) {
  const Config c = parse_config(embedded::kSimYaml, std::string(embedded::kSimName));
  VirtualClock clock;
  SharedScene scene(sim::lab_room_scene(c));
  SimWorld world(c, scene, clock);
  LatestBox<SpeechHeard> speech;
  LatestBox<EyesShown> eyes;
  LatestBox<GazeObservation> gaze;
  Collect records;
  world.attach(speech, eyes, gaze, &records, Nanos{0});
  const Nanos frame = from_seconds(1.0 / c.loop.rate_hz);
  HeadObservation o;
  // On time: one frame a read, none dropped.
  for (int i = 0; i < 30; ++i) {
    ASSERT_TRUE(world.read(o, 100ms));
    EXPECT_EQ(o.stamp, frame * i);
  }
  EXPECT_EQ(world.dropped_frames(), 0u);
  // The reader spends 5 frame periods on one frame: the next read gives the newest frame, not
  // the next one; the four between pass unseen.
  clock.advance_by(5 * frame);
  ASSERT_TRUE(world.read(o, 100ms));
  EXPECT_EQ(o.stamp, frame * 34);
  EXPECT_EQ(world.dropped_frames(), 4u);
  ASSERT_TRUE(world.read(o, 100ms));
  EXPECT_EQ(o.stamp, frame * 35);
  EXPECT_EQ(world.dropped_frames(), 4u);
  // The truth records (every third frame) kept their rate through the unseen frames.
  ASSERT_EQ(records.t.size(), 12u);  // frames 0, 3, …, 33
  for (std::size_t i = 0; i < records.t.size(); ++i)
    EXPECT_NEAR(records.t[i], to_seconds(frame * static_cast<int>(3 * i)), 1e-6) << i;
}

}  // namespace
}  // namespace eyecontact
