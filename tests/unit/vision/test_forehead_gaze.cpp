// The FDM as the daemon runs it (ForeheadGazeSource): a forehead "camera" that is an image
// sequence made of Debian's photos — frontal portraits, then frames of a real video with no face
// (dlib's examples/video_frames: objects on a table) — must report the debounced gaze crossing
// on, then off, on the frames vision.fdm.on_frames / off_frames say; on its own thread into a
// LatestBox as the pipeline's gaze channel; and refuse to start without its camera or model.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "eyecontact/vision/face_detector.hpp"
#include "eyecontact/vision/forehead_gaze_source.hpp"
#include "fdm_frames.hpp"
#include "photos.hpp"
#include "test_support/temp_dir.hpp"

namespace eyecontact::vision {
namespace {

using namespace std::chrono_literals;

using fdm_frames::write_sequence;

Config fdm_config(const std::string& device) {
  Config c;
  c.vision.source = HeadInput::kNone;  // the FDM alone
  c.vision.fdm.device = device;
  c.vision.fdm.on_frames = 3;
  c.vision.fdm.off_frames = 3;
  c.vision.camera.fps = 25.0;
  return c;
}

TEST(ForeheadGazeSource, ReportsTheCrossingOnFrontalFacesAndItsEndWithoutThem) {
  test_support::TempDir dir;
  const Config c = fdm_config(write_sequence(dir, 6, 6));
  VirtualClock clock;
  ForeheadGazeSource fdm(c, clock);
  LatestBox<GazeObservation> box;
  std::vector<bool> crossing;
  std::vector<Nanos> stamps;
  while (fdm.step(box, 1000ms)) {
    GazeObservation g;
    ASSERT_TRUE(box.take(g));
    crossing.push_back(g.crossing);
    stamps.push_back(g.stamp);
    // The confidence is that of this frame's most frontal face: none on the face-free frames,
    // while the debounced crossing is still on.
    if (crossing.size() <= 6) {
      EXPECT_GT(g.confidence, 0.2);
    } else {
      EXPECT_EQ(g.confidence, 0.0);
    }
  }
  EXPECT_TRUE(fdm.finished());
  // On at the 3rd frontal frame, off at the 3rd frame without a face.
  const std::vector<bool> expected{false, false, true, true, true, true,
                                   true,  true,  false, false, false, false};
  EXPECT_EQ(crossing, expected);
  ASSERT_EQ(stamps.size(), 12u);
  for (std::size_t i = 1; i < stamps.size(); ++i)
    EXPECT_EQ(stamps[i] - stamps[i - 1], 40ms);
  const ForeheadGazeSource::Stats s = fdm.stats();
  EXPECT_EQ(s.frames, 12u);
  EXPECT_EQ(s.crossings, 1u);
  EXPECT_FALSE(s.looking);
  EXPECT_EQ(s.failures, 0u);
}

TEST(ForeheadGazeSource, ItsThreadPublishesIntoTheGazeBox) {
  test_support::TempDir dir;
  Config c = fdm_config(write_sequence(dir, 8, 8));
  c.vision.camera.fps = 60.0;
  SteadyClock clock;
  ForeheadGazeSource fdm(c, clock);
  LatestBox<GazeObservation> box;  // the loop reads it, the fdm thread writes it
  fdm.start(box);
  EXPECT_TRUE(fdm.running());
  bool saw_crossing = false;
  GazeObservation last;
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (!(fdm.finished() && box.published() == 16) && std::chrono::steady_clock::now() < deadline) {
    GazeObservation g;
    if (box.take(g)) {
      saw_crossing = saw_crossing || g.crossing;
      last = g;
    }
    std::this_thread::sleep_for(1ms);
  }
  GazeObservation g;
  if (box.take(g)) last = g;
  const auto t0 = std::chrono::steady_clock::now();
  fdm.stop();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 500ms);  // prompt
  EXPECT_FALSE(fdm.running());
  EXPECT_EQ(box.published(), 16u);
  EXPECT_TRUE(saw_crossing);
  EXPECT_FALSE(last.crossing);  // the sequence ends without a face
  EXPECT_EQ(fdm.stats().crossings, 1u);
  fdm.stop();  // idempotent
}

TEST(ForeheadGazeSource, AMissingCameraRefusesToStart) {
  VirtualClock clock;
  try {
    ForeheadGazeSource fdm(fdm_config("/dev/video-eyecontact-none"), clock);
    FAIL() << "started without its camera";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("vision.fdm.device"), std::string::npos) << what;
    EXPECT_NE(what.find("/dev/video-eyecontact-none"), std::string::npos) << what;
  }
}

TEST(ForeheadGazeSource, ThePersonCamerasDeviceIsRefused) {
  Config c = fdm_config("/dev/video4");
  c.vision.source = HeadInput::kCamera;
  c.vision.camera.device = "/dev/video4";
  VirtualClock clock;
  try {
    ForeheadGazeSource fdm(c, clock);
    FAIL() << "accepted the person camera as the forehead camera";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("vision.camera.device"), std::string::npos) << e.what();
  }
}

TEST(ForeheadGazeSource, AMissingModelRefusesToStart) {
  test_support::TempDir dir;
  Config c = fdm_config(write_sequence(dir, 1, 0));
  c.vision.models.blazeface = "models/not-fetched/blazeface.onnx";
  VirtualClock clock;
  EXPECT_THROW(ForeheadGazeSource(c, clock), ModelError);
}

}  // namespace
}  // namespace eyecontact::vision
