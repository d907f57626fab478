// The robot's FDM as the daemon wires it: RobotRig makes the forehead camera's ForeheadGazeSource
// when vision.fdm.device is set, and attach() points it at the pipeline's gaze channel, which
// the loop reads. The camera here is an image sequence of Debian's photos: frontal portraits,
// then frames of dlib's face-free video (unit/vision/fdm_frames.hpp).
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "eyecontact/runtime/robot_rig.hpp"
#include "eyecontact/runtime/pipeline.hpp"
#include "eyecontact/vision/forehead_gaze_source.hpp"
#include "test_support/temp_dir.hpp"
#include "unit/vision/fdm_frames.hpp"

namespace eyecontact {
namespace {

using namespace std::chrono_literals;

using vision::fdm_frames::write_sequence;

Config robot_config(const std::string& fdm_device) {
  Config c;
  c.devices.laser.port = "none";
  c.devices.ptu.port = "none";
  c.vision.source = HeadInput::kNone;
  c.vision.fdm.device = fdm_device;
  c.vision.fdm.on_frames = 3;
  c.vision.fdm.off_frames = 3;
  c.vision.camera.fps = 60.0;
  return c;
}

TEST(RobotRigFdm, TheForeheadCameraFeedsThePipelinesGazeChannel) {
  test_support::TempDir dir;
  const Config c = robot_config(write_sequence(dir, 6, 6));
  SteadyClock clock;
  RobotRig devices(c, dir.path(), clock);
  ASSERT_NE(devices.gaze_source(), nullptr);
  EXPECT_NE(devices.describe().find("FDM on forehead camera " + c.vision.fdm.device),
            std::string::npos)
      << devices.describe();
  Pipeline pipeline(c.queues, devices.components(), clock);
  devices.attach(pipeline.channels(), nullptr, Nanos{0});  // the daemon's line
  LatestBox<GazeObservation>& gaze = pipeline.channels().gaze;
  bool crossed = false;
  GazeObservation last;
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (!(devices.gaze_source()->finished() && gaze.published() == 12) &&
         std::chrono::steady_clock::now() < deadline) {
    GazeObservation g;
    if (gaze.take(g)) {
      crossed = crossed || g.crossing;
      last = g;
    }
    std::this_thread::sleep_for(1ms);
  }
  GazeObservation g;
  if (gaze.take(g)) last = g;
  devices.stop();
  EXPECT_EQ(gaze.published(), 12u);
  EXPECT_TRUE(crossed);
  EXPECT_FALSE(last.crossing);
  EXPECT_EQ(devices.gaze_source()->stats().crossings, 1u);
}

TEST(RobotRigFdm, NoForeheadCameraNoFdm) {
  test_support::TempDir dir;
  SteadyClock clock;
  RobotRig devices(robot_config("none"), dir.path(), clock);
  EXPECT_EQ(devices.gaze_source(), nullptr);
  EXPECT_NE(devices.describe().find("no FDM"), std::string::npos) << devices.describe();
  Pipeline pipeline(QueueConfig{}, devices.components(), clock);
  devices.attach(pipeline.channels(), nullptr, Nanos{0});  // no FDM: nothing starts
  devices.stop();
  EXPECT_EQ(pipeline.channels().gaze.published(), 0u);
}

TEST(RobotRigFdm, AMissingForeheadCameraStopsStartUp) {
  test_support::TempDir dir;
  SteadyClock clock;
  try {
    RobotRig devices(robot_config("/dev/video-eyecontact-none"), dir.path(), clock);
    FAIL() << "the devices started without the forehead camera";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("vision.fdm.device"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace eyecontact
