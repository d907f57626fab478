// The HDTM/FDM pipeline (BlazeFace → dlib 68 → solvePnP) on real photos from Debian packages.
// No photo has head-pose ground truth, so these test what must hold anyway:
// detection and its absence, mirror symmetry, in-plane rotation = camera roll, scale and crop
// invariance with intrinsics that follow the image, and golden values against regressions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include <opencv2/imgproc.hpp>

#include "eyecontact/vision/face_analyzer.hpp"
#include "eyecontact/vision/frontal_face.hpp"
#include "eyecontact/vision/head_pose.hpp"
#include "eyecontact/vision/head_tracker.hpp"
#include "photos.hpp"

namespace eyecontact::vision {
namespace {

using namespace photos;

CameraIntrinsics intrinsics_for(const cv::Mat& m) {
  return CameraIntrinsics::from_hfov(m.cols, m.rows, deg_to_rad(60.0));
}

double deg(double rad) { return rad_to_deg(rad); }

// Angle of the rotation between two orientations, degrees.
double rotation_gap_deg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return deg(Eigen::AngleAxisd(a.transpose() * b).angle());
}

class Photos : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { analyzer_ = std::make_unique<FaceAnalyzer>(AnalyzerOptions{}); }
  static void TearDownTestSuite() { analyzer_.reset(); }

  static std::vector<FaceResult> faces(const cv::Mat& m, std::optional<CameraIntrinsics> k = {}) {
    return analyzer_->analyze(m, k ? *k : intrinsics_for(m));
  }
  static FaceResult one_face(const cv::Mat& m, std::optional<CameraIntrinsics> k = {}) {
    const std::vector<FaceResult> f = faces(m, k);
    EXPECT_EQ(f.size(), 1u);
    if (f.empty()) return FaceResult{};
    EXPECT_EQ(f.front().pose.quality, PoseQuality::kFine);
    return f.front();
  }
  static std::unique_ptr<FaceAnalyzer> analyzer_;
};
std::unique_ptr<FaceAnalyzer> Photos::analyzer_;

// The four clean portraits, each with a bound on its single-frame pitch noise: the SD of the pitch
// over frames that differ only by camera noise, pinned by PerFramePoseNoiseIsBounded (measured
// 0.57°, 2.31°, 0.27°, 0.41°; docs/vision.md). The dlib predictor is sensitive to its input at
// the sub-pixel level (a 1 % shift of the box moves grace_hopper's brows by 2–3 px), and the
// generic-face PnP turns that into pitch. Two single frames of one head therefore differ in pitch
// by up to ≈2√2 of that SD, which is what single-frame comparisons allow (at least 2.5°); the
// tracker's filtered pose on video is what must stay within 2° (MirroredVideoKeepsPitch).
struct Portrait {
  std::string path;
  double pitch_noise_deg;
};
const Portrait kPortraits[] = {
    {kAstronaut, 1.2}, {kGraceHopper, 3.0}, {kHelen1, 0.6}, {kHelen2, 0.6}};
double single_frame_tolerance_deg(const Portrait& p) {
  return std::max(2.5, 2.0 * std::sqrt(2.0) * p.pitch_noise_deg);
}

// `n` copies of `img` with camera noise (Gaussian, SD 2 grey levels; seeded), as a still head in
// front of a real camera gives.
std::vector<cv::Mat> noisy_frames(const cv::Mat& img, int n, std::uint64_t seed) {
  cv::RNG rng(seed);
  std::vector<cv::Mat> out;
  for (int i = 0; i < n; ++i) {
    cv::Mat noise(img.size(), CV_16SC3), f;
    rng.fill(noise, cv::RNG::NORMAL, 0.0, 2.0);
    img.convertTo(f, CV_16SC3);
    f += noise;
    f.convertTo(f, CV_8UC3);
    out.push_back(f);
  }
  return out;
}

double sd(const std::vector<double>& v) {
  double mean = 0.0, sq = 0.0;
  for (double x : v) mean += x / static_cast<double>(v.size());
  for (double x : v) sq += (x - mean) * (x - mean) / static_cast<double>(v.size());
  return std::sqrt(sq);
}

TEST_F(Photos, FindsExactlyOneFaceOnEachPortrait) {
  for (const std::string& p : {kAstronaut, kGraceHopper, kHelen1, kHelen2, kCamera}) {
    SCOPED_TRACE(p);
    const FaceResult f = one_face(load(p));
    EXPECT_GT(f.detection.score, 0.75f);
    EXPECT_GT(f.detection.box.width, 60.0f);
    EXPECT_GT(f.confidence, 0.2);
  }
}

TEST_F(Photos, FindsNoFaceWhereThereIsNone) {
  // Coffee, a cat, a rocket, coins, bricks, fruit, a building, a mandrill, a house, a board.
  for (const std::string& p :
       {kSkimage + "coffee.png", kSkimage + "chelsea.png", kSkimage + "rocket.jpg",
        kSkimage + "coins.png", kSkimage + "brick.png", kOpencvData + "fruits.jpg",
        kOpencvData + "building.jpg", kOpencvData + "baboon.jpg", kOpencvData + "home.jpg",
        kOpencvData + "board.jpg"}) {
    SCOPED_TRACE(p);
    EXPECT_TRUE(faces(load(p)).empty());
  }
}

TEST_F(Photos, FindsASmallFaceInTiles) {
  // messi5.jpg: a 33-pixel face in a 548×342 frame, too small for one 128×128 letterbox.
  const std::vector<FaceResult> f = faces(load(kOpencvData + "messi5.jpg"));
  ASSERT_EQ(f.size(), 1u);
  EXPECT_LT(f.front().detection.box.width, 50.0f);
}

TEST_F(Photos, MirroringNegatesYawAndRollKeepsPitch) {
  for (const Portrait& p : kPortraits) {
    SCOPED_TRACE(p.path);
    const cv::Mat img = load(p.path);
    cv::Mat flipped;
    cv::flip(img, flipped, 1);
    const FaceResult a = one_face(img), b = one_face(flipped);
    // Measured (docs/vision.md): |Δyaw| ≤ 0.4°, |Δroll| ≤ 0.3°, |Δpitch| ≤ 1.9° (astronaut).
    // The landmarks are mirror-averaged (Dlib68Landmarker), so what is left is the detector's
    // box, which moves by 1–2 px under mirroring, and the predictor's pitch noise.
    EXPECT_NEAR(deg(a.pose.yaw_rad), -deg(b.pose.yaw_rad), 1.5);
    EXPECT_NEAR(deg(a.pose.roll_rad), -deg(b.pose.roll_rad), 1.5);
    EXPECT_NEAR(deg(a.pose.pitch_rad), deg(b.pose.pitch_rad), single_frame_tolerance_deg(p));
    EXPECT_NEAR(a.pose.position_m.y(), -b.pose.position_m.y(), 0.01);
  }
}

// The learned pose (vision.pose: learned, opt-in) on the real portraits, beside PnP's: what the
// synthetic gap does to it (docs/vision.md, "The learned pose"). It was trained on rendered heads
// of the mean face's shape, and a real face's shape moves PnP's angles in ways it never saw, so it
// is looser than PnP under mirroring (its keypoint input is not mirror-symmetric either) and reads
// every face's pitch lower. Measured with the built-in model: mirror |Δyaw| ≤ 1.6°, |Δpitch| ≤
// 5.8°, |Δroll| ≤ 2.7°; against PnP 1.4–5.1° further round in yaw, 4.9–7.2° lower in pitch.
TEST_F(Photos, TheLearnedPoseOnRealPortraits) {
  AnalyzerOptions o;
  o.pose = PoseSolverKind::kLearned;
  FaceAnalyzer learned(o);
  for (const Portrait& p : kPortraits) {
    SCOPED_TRACE(p.path);
    const cv::Mat img = load(p.path);
    cv::Mat flipped;
    cv::flip(img, flipped, 1);
    const auto fa = learned.analyze(img, intrinsics_for(img));
    const auto fb = learned.analyze(flipped, intrinsics_for(flipped));
    ASSERT_EQ(fa.size(), 1u);
    ASSERT_EQ(fb.size(), 1u);
    const HeadPose& a = fa.front().pose;
    const HeadPose& b = fb.front().pose;
    const HeadPose& pnp = fa.front().fit_pose;
    std::cout << fmt::format(
        "{}: learned ({:.1f}, {:.1f}, {:.1f}), mirrored ({:.1f}, {:.1f}, {:.1f}); PnP ({:.1f}, {:.1f}, "
        "{:.1f})\n",
        p.path.substr(p.path.rfind('/') + 1), deg(a.yaw_rad), deg(a.pitch_rad), deg(a.roll_rad),
        deg(b.yaw_rad), deg(b.pitch_rad), deg(b.roll_rad), deg(pnp.yaw_rad), deg(pnp.pitch_rad),
        deg(pnp.roll_rad));
    EXPECT_NEAR(deg(a.yaw_rad), -deg(b.yaw_rad), 3.5);
    EXPECT_NEAR(deg(a.pitch_rad), deg(b.pitch_rad), 8.0);
    EXPECT_NEAR(deg(a.roll_rad), -deg(b.roll_rad), 3.5);
    EXPECT_NEAR(deg(a.yaw_rad), deg(pnp.yaw_rad), 8.0);
    EXPECT_NEAR(deg(a.pitch_rad), deg(pnp.pitch_rad), 10.0);
    // The PnP pose it corrects is the default pipeline's, unchanged.
    const FaceResult d = one_face(img);
    EXPECT_LT(rotation_gap_deg(d.pose.rotation, pnp.rotation), 1e-6);
  }
}

TEST_F(Photos, PerFramePoseNoiseIsBounded) {
  // A still head, 12 camera frames: how much a single frame's angles scatter.
  for (const Portrait& p : kPortraits) {
    SCOPED_TRACE(p.path);
    std::vector<double> yaw, pitch, roll;
    for (const cv::Mat& f : noisy_frames(load(p.path), 12, 7)) {
      const FaceResult r = one_face(f);
      yaw.push_back(deg(r.pose.yaw_rad));
      pitch.push_back(deg(r.pose.pitch_rad));
      roll.push_back(deg(r.pose.roll_rad));
    }
    std::cout << fmt::format("per-frame SD {}: yaw {:.2f}°, pitch {:.2f}°, roll {:.2f}°\n",
                             p.path.substr(p.path.rfind('/') + 1), sd(yaw), sd(pitch), sd(roll));
    EXPECT_LT(sd(pitch), p.pitch_noise_deg);
    EXPECT_LT(sd(yaw), 0.8);
    EXPECT_LT(sd(roll), 0.5);
  }
}

TEST_F(Photos, MirroredVideoKeepsPitch) {
  // What the daemon reports: the tracker's filtered pose after 1 s (30 frames) of a still head
  // with camera noise, and of the mirror image of the same frames. Measured ≤ 0.9° pitch,
  // ≤ 1.3° yaw, ≤ 0.2° roll.
  for (const Portrait& p : kPortraits) {
    SCOPED_TRACE(p.path);
    const std::vector<cv::Mat> frames = noisy_frames(load(p.path), 30, 11);
    HeadPose last[2];
    for (int mirrored = 0; mirrored < 2; ++mirrored) {
      HeadTracker tracker(HeadTrackerOptions{});
      std::int64_t t = 0;
      for (const cv::Mat& f : frames) {
        cv::Mat in = f;
        if (mirrored) cv::flip(f, in, 1);
        last[mirrored] = tracker.update(in, Nanos{t += 33'333'333}, intrinsics_for(in)).pose;
      }
      ASSERT_NE(last[mirrored].quality, PoseQuality::kNone);
    }
    std::cout << fmt::format("mirrored video {}: Δyaw {:.2f}°, Δpitch {:.2f}°, Δroll {:.2f}°\n",
                             p.path.substr(p.path.rfind('/') + 1),
                             deg(last[0].yaw_rad + last[1].yaw_rad),
                             deg(last[0].pitch_rad - last[1].pitch_rad),
                             deg(last[0].roll_rad + last[1].roll_rad));
    EXPECT_NEAR(deg(last[0].yaw_rad), -deg(last[1].yaw_rad), 2.0);
    EXPECT_NEAR(deg(last[0].roll_rad), -deg(last[1].roll_rad), 2.0);
    EXPECT_NEAR(deg(last[0].pitch_rad), deg(last[1].pitch_rad), 2.0);
  }
}

TEST_F(Photos, RotatingTheImageIsACameraRoll) {
  // Rotating the image counter-clockwise by θ about the principal point = rolling the camera:
  // the head's rotation in the camera frame becomes Rx(−θ)·R (x = optical axis), so roll grows
  // by θ and, for a head that is not frontal, yaw and pitch mix by exactly that rotation.
  for (const Portrait& p : kPortraits)
    for (double theta : {-15.0, 15.0}) {
      SCOPED_TRACE(p.path + " theta " + std::to_string(theta));
      const cv::Mat img = load(p.path);
      cv::Mat rotated;
      const cv::Mat m = cv::getRotationMatrix2D(
          cv::Point2f(0.5f * static_cast<float>(img.cols), 0.5f * static_cast<float>(img.rows)),
          theta, 1.0);
      cv::warpAffine(img, rotated, m, img.size(), cv::INTER_LINEAR);
      const FaceResult a = one_face(img), b = one_face(rotated);
      const Eigen::Matrix3d predicted =
          Eigen::AngleAxisd(deg_to_rad(-theta), Eigen::Vector3d::UnitX()).matrix() * a.pose.rotation;
      // Measured: within 1.7° (grace_hopper), the roll change within 0.6° of θ.
      EXPECT_LT(rotation_gap_deg(predicted, b.pose.rotation), single_frame_tolerance_deg(p));
      EXPECT_NEAR(deg(angle_diff(b.pose.roll_rad, a.pose.roll_rad)), theta, 1.5);
    }
}

TEST_F(Photos, ScaleAndCropLeaveThePoseAlone) {
  // Measured: rotation within 1.4° (4.5° on grace_hopper, its pitch noise), distance within 1 %.
  for (const Portrait& p : kPortraits) {
    SCOPED_TRACE(p.path);
    const double tolerance = single_frame_tolerance_deg(p);
    const cv::Mat img = load(p.path);
    const CameraIntrinsics k = intrinsics_for(img);
    const FaceResult a = one_face(img, k);
    for (double s : {0.75, 1.5}) {
      SCOPED_TRACE("scale " + std::to_string(s));
      cv::Mat scaled;
      cv::resize(img, scaled, cv::Size(), s, s, s < 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
      const FaceResult b = one_face(scaled, k.scaled(s));
      EXPECT_LT(rotation_gap_deg(a.pose.rotation, b.pose.rotation), tolerance);
      EXPECT_NEAR(b.pose.position_m.norm() / a.pose.position_m.norm(), 1.0, 0.03);
    }
    // A crop with a face-width margin, the same lens (principal point moved with the crop).
    const cv::Rect2f box = a.detection.box;
    const cv::Rect crop = cv::Rect(cv::Rect2f(box.x - box.width, box.y - box.height,
                                              3 * box.width, 3 * box.height)) &
                          cv::Rect(0, 0, img.cols, img.rows);
    const FaceResult c = one_face(img(crop).clone(), k.cropped(crop.x, crop.y));
    EXPECT_LT(rotation_gap_deg(a.pose.rotation, c.pose.rotation), tolerance);
    EXPECT_NEAR(c.pose.position_m.norm() / a.pose.position_m.norm(), 1.0, 0.03);
  }
}

TEST_F(Photos, GoldenValues) {
  // Recorded from this pipeline (BlazeFace front 1.2.0, dlib 19.24 sp68 mirror-averaged at
  // ≥ 320 px, canonical mesh, 60° hfov) to catch regressions; they are not ground truth
  // (docs/vision.md). grace_hopper's pitch has 2.4° of per-frame noise: a change anywhere
  // upstream (even a sub-pixel one) moves it, and the values must then be recorded again.
  const struct {
    std::string path;
    double yaw, pitch, roll;
  } golden[] = {
      {kAstronaut, 4.6, -7.5, -2.7},
      {kGraceHopper, -1.5, -4.5, 2.8},
      {kHelen1, -10.5, -13.9, -3.0},
      {kHelen2, -12.2, -3.9, 0.7},
      {kCamera, -1.4, -40.8, -4.0},
  };
  for (const auto& g : golden) {
    SCOPED_TRACE(g.path);
    const FaceResult f = one_face(load(g.path));
    EXPECT_NEAR(deg(f.pose.yaw_rad), g.yaw, 1.0);
    EXPECT_NEAR(deg(f.pose.pitch_rad), g.pitch, 1.0);
    EXPECT_NEAR(deg(f.pose.roll_rad), g.roll, 1.0);
  }
}

TEST_F(Photos, CascadeBaselinesFindThePortraits) {
  for (FaceDetectorKind kind : {FaceDetectorKind::kHaar, FaceDetectorKind::kLbp}) {
    AnalyzerOptions o;
    o.detector = kind;
    o.profile_fallback = false;
    FaceAnalyzer cascade(o);
    for (const Portrait& p : {kPortraits[1], kPortraits[3]}) {  // grace_hopper, 230501201_1
      SCOPED_TRACE(p.path);
      const cv::Mat img = load(p.path);
      const std::vector<FaceResult> f = cascade.analyze(img, intrinsics_for(img));
      ASSERT_GE(f.size(), 1u);
      // Same face as BlazeFace's, and the same pose within a few degrees (another box: another
      // draw of the landmark noise; measured 6.5° haar on grace_hopper, ≤ 1.9° otherwise).
      const FaceResult b = one_face(img);
      EXPECT_GT(iou(f.front().detection.box, b.detection.box), 0.4f);
      EXPECT_LT(rotation_gap_deg(f.front().pose.rotation, b.pose.rotation),
                single_frame_tolerance_deg(p) + 1.0);
    }
  }
}

TEST_F(Photos, FdmCallsANearFrontalFaceFrontalAndATurnedOneNot) {
  VisionConfig v;
  v.fdm.max_yaw_rad = deg_to_rad(8.0);
  v.fdm.max_pitch_rad = deg_to_rad(10.0);
  v.fdm.on_frames = 3;
  FrontalFaceDetector fdm(v);
  const cv::Mat grace = load(kGraceHopper), turned = load(kHelen2);
  const CameraIntrinsics kg = intrinsics_for(grace), kt = intrinsics_for(turned);
  EXPECT_FALSE(fdm.update(turned, Nanos{0}, kt).frontal_raw);
  FdmObservation o;
  for (int i = 0; i < 3; ++i) {
    o = fdm.update(grace, Nanos{i + 1}, kg);
    EXPECT_TRUE(o.frontal_raw);
    EXPECT_EQ(o.looking, i == 2);  // debounced: the third frontal frame
  }
  EXPECT_TRUE(o.changed);
  EXPECT_EQ(o.faces, 1);
}

TEST_F(Photos, TrackerTracksHoldsLosesAndReacquires) {
  HeadTrackerOptions o;
  o.hold_frames = 2;
  o.camera = Pose3::from_ypr({1.5, 0.0, 1.2}, kPi, 0.0, 0.0);
  HeadTracker tracker(o);
  // A 640×480 camera frame with the portrait in it.
  cv::Mat frame(480, 640, CV_8UC3, cv::Scalar(40, 40, 40));
  const cv::Mat portrait = load(kGraceHopper);
  cv::Mat small;
  cv::resize(portrait, small, cv::Size(256, 300), 0, 0, cv::INTER_AREA);
  small.copyTo(frame(cv::Rect(300, 100, 256, 300)));
  const cv::Mat blank(480, 640, CV_8UC3, cv::Scalar(40, 40, 40));
  const CameraIntrinsics k = intrinsics_for(frame);
  std::int64_t t = 0;
  const auto next = [&] { return Nanos{t += 33'333'333}; };

  HeadFrame f = tracker.update(frame, next(), k);
  EXPECT_TRUE(f.searched);
  ASSERT_TRUE(f.observation.visible);
  const HeadObservation first = f.observation;
  f = tracker.update(frame, next(), k);
  EXPECT_FALSE(f.searched);
  ASSERT_TRUE(f.roi.has_value());
  EXPECT_TRUE(f.observation.visible);
  EXPECT_NEAR(f.observation.yaw_rad, first.yaw_rad, deg_to_rad(1.0));
  // In the room the person is in front of the camera (x < 1.5), facing it (|yaw| small).
  EXPECT_LT(f.observation.x_m, 1.5);
  EXPECT_LT(std::abs(f.observation.yaw_rad), deg_to_rad(20.0));
  // Lost: held for hold_frames with falling confidence, then not visible.
  f = tracker.update(blank, next(), k);
  EXPECT_TRUE(f.held);
  EXPECT_TRUE(f.observation.visible);
  EXPECT_LT(f.observation.confidence, first.confidence);
  f = tracker.update(blank, next(), k);
  EXPECT_TRUE(f.held);
  f = tracker.update(blank, next(), k);
  EXPECT_FALSE(f.observation.visible);
  EXPECT_FALSE(tracker.tracking());
  f = tracker.update(frame, next(), k);
  EXPECT_TRUE(f.searched);
  EXPECT_TRUE(f.observation.visible);
}

TEST_F(Photos, ProfileFallbackGivesTheSideOfTheTurn) {
  // The HELEN subjects turn to their right (negative yaw by the fine pose); the profile cascade,
  // the wide-yaw fallback, must report the same side, and the other one on the mirror image.
  for (const std::string& p : {kHelen1, kHelen2}) {
    SCOPED_TRACE(p);
    const cv::Mat img = load(p);
    cv::Mat flipped;
    cv::flip(img, flipped, 1);
    const cv::Rect whole(0, 0, img.cols, img.rows);
    const std::vector<FaceResult> a = analyzer_->find_profiles(img, intrinsics_for(img), whole);
    const std::vector<FaceResult> b =
        analyzer_->find_profiles(flipped, intrinsics_for(flipped), whole);
    ASSERT_FALSE(a.empty());
    ASSERT_FALSE(b.empty());
    EXPECT_EQ(a.front().pose.quality, PoseQuality::kCoarse);
    EXPECT_LT(a.front().pose.yaw_rad, deg_to_rad(-45.0));
    EXPECT_GT(b.front().pose.yaw_rad, deg_to_rad(45.0));
    EXPECT_LT(a.front().confidence, 0.5);
    EXPECT_LT(one_face(img).pose.yaw_rad, 0.0);
  }
}

TEST(VisionModels, AMissingModelIsAnActionableError) {
  AnalyzerOptions o;
  o.models.blazeface = "models/nowhere/blazeface.onnx";
  try {
    FaceAnalyzer a(o);
    FAIL() << "no error for a missing model";
  } catch (const ModelError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("vision.models.blazeface"), std::string::npos) << what;
    EXPECT_NE(what.find("tools/fetch-models"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace eyecontact::vision
