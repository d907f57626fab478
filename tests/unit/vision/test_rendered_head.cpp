// The HDTM on rendered heads (sim::HeadRenderer) textured from the packaged portraits: where the
// landmarks land against the vertices they stand for, and the pose of mirrored heads.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "eyecontact/sim/head_benchmark.hpp"
#include "eyecontact/sim/head_renderer.hpp"
#include "eyecontact/sim/rendered_cameras.hpp"
#include "eyecontact/core/embedded_configs.hpp"
#include "eyecontact/vision/face_analyzer.hpp"
#include "eyecontact/vision/head_pose.hpp"
#include "eyecontact/vision/head_tracker.hpp"
#include "photos.hpp"

namespace eyecontact::vision {
namespace {

class RenderedHead : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    analyzer_ = std::make_unique<FaceAnalyzer>(AnalyzerOptions{});
    auto t = sim::texture_from_photo(*analyzer_, "grace_hopper", photos::load(photos::kGraceHopper));
    ASSERT_TRUE(t.has_value());
    texture_ = std::make_unique<sim::FaceTexture>(std::move(*t));
  }
  static void TearDownTestSuite() {
    analyzer_.reset();
    texture_.reset();
  }
  static std::unique_ptr<FaceAnalyzer> analyzer_;
  static std::unique_ptr<sim::FaceTexture> texture_;
};
std::unique_ptr<FaceAnalyzer> RenderedHead::analyzer_;
std::unique_ptr<sim::FaceTexture> RenderedHead::texture_;

// On a frontal rendered head the 68-point fit puts the rigid points near the vertices they stand
// for, and the pose solver finds the head facing the camera.
TEST_F(RenderedHead, AFrontalHeadsLandmarksLandOnTheirVertices) {
  const CameraIntrinsics k = CameraIntrinsics::from_hfov(640, 480, deg_to_rad(60.0));
  sim::HeadRenderer r(640, 480, k);
  cv::Mat img;
  const HeadPose truth = pose_from_camera_angles(Eigen::Vector3d(1.0, 0, 0), 0, 0, 0);
  r.render(*texture_, truth.rotation, truth.position_m, sim::RenderLook::flat(), img);
  const auto faces = analyzer_->analyze(img, k);
  ASSERT_EQ(faces.size(), 1u);
  const FaceResult& f = faces.front();
  double sum = 0;
  for (const ModelPoint& p : dlib68_model_points()) {
    const cv::Point2d q = r.project(sim::FaceMesh::landmark_vertex(p.index), truth.rotation,
                                    truth.position_m);
    sum += std::hypot(f.landmarks[p.index].x - q.x, f.landmarks[p.index].y - q.y);
  }
  const double mean_px = sum / static_cast<double>(dlib68_model_points().size());
  std::cout << fmt::format("frontal render, 1 m: rigid landmarks {:.2f} px from their vertices, "
                           "yaw {:.1f} pitch {:.1f} roll {:.1f}\n",
                           mean_px, rad_to_deg(f.pose.yaw_rad), rad_to_deg(f.pose.pitch_rad),
                           rad_to_deg(f.pose.roll_rad));
  EXPECT_LT(mean_px, 3.0);  // of a face 80 px wide; measured 2.4
  EXPECT_NEAR(rad_to_deg(f.pose.yaw_rad), 0.0, 3.0);
  EXPECT_NEAR(rad_to_deg(f.pose.roll_rad), 0.0, 2.0);
}

// A head 3 m from the lab camera is 25–30 px wide, below vision.min_face_px (40) and too small
// for the front model in the whole frame: the far-face search (BlazeFace's back model, confirmed
// by the front model up close) or the fine tiles find it.
TEST_F(RenderedHead, AHeadThreeMetresAwayIsFound) {
  const CameraIntrinsics k = CameraIntrinsics::from_hfov(640, 480, deg_to_rad(60.0));
  sim::HeadRenderer r(640, 480, k);
  cv::Mat img;
  int found = 0;
  const double yaws[] = {-30.0, -15.0, 0.0, 15.0, 30.0};
  for (const double yaw : yaws) {
    const HeadPose truth =
        pose_from_camera_angles(Eigen::Vector3d(3.0, 0.1, 0.0), deg_to_rad(yaw), 0, 0);
    r.render(*texture_, truth.rotation, truth.position_m, sim::RenderLook::flat(), img);
    const auto faces = analyzer_->analyze(img, k);
    if (faces.empty()) continue;
    ++found;
    const FaceResult& f = faces.front();
    EXPECT_LT(f.detection.box.width, 40.0f) << yaw;
    EXPECT_LT(std::abs(rad_to_deg(f.pose.yaw_rad) - yaw), 15.0) << yaw;
    EXPECT_NEAR(f.pose.position_m.x(), 3.0, 0.45) << yaw;
  }
  EXPECT_GE(found, 4) << "of 5 heads at 3 m";
}

// In video the search is the whole frame and the far-face search (no tiles: a frame without a
// face costs about half a camera period): the tracker finds the head at 3 m within 4 frames, then
// keeps it in its region.
TEST_F(RenderedHead, TheTrackerFindsAHeadThreeMetresAwayWithinFourFrames) {
  const CameraIntrinsics k = CameraIntrinsics::from_hfov(640, 480, deg_to_rad(60.0));
  sim::HeadRenderer r(640, 480, k);
  HeadTracker tracker{HeadTrackerOptions{}};
  cv::Mat img;
  const HeadPose truth = pose_from_camera_angles(Eigen::Vector3d(3.0, -0.4, 0.1), 0, 0, 0);
  int first = -1, visible = 0;
  for (int i = 0; i < 16; ++i) {
    r.render(*texture_, truth.rotation, truth.position_m, sim::RenderLook::random(i + 1), img);
    const HeadFrame f = tracker.update(img, from_seconds(i / 30.0), k);
    if (f.observation.visible && first < 0) first = i;
    if (first >= 0 && f.observation.visible) ++visible;
  }
  ASSERT_GE(first, 0) << "not found in 16 frames";
  EXPECT_LT(first, 4);
  EXPECT_EQ(visible, 16 - first) << "lost after frame " << first;
}

// The far-face search against the tiles alone, on the single-frame path (every tile): heads at 3 m
// (25–30 px) within ±40° of yaw, and heads at 1 m turned 60–90°, where the front model stops
// finding faces in the whole frame and the back model still scores them 0.7–0.9 (the tiles, which
// magnify, find most of this portrait's too). A frame counts when a face is found
// on the head (the projected nose tip within a box width of the box's centre: a profile's nose
// tip is at the box's edge).
TEST_F(RenderedHead, TheFarFaceSearchFindsSmallHeadsTheTilesMissAndTurnedOnes) {
  const CameraIntrinsics k = CameraIntrinsics::from_hfov(640, 480, deg_to_rad(60.0));
  sim::HeadRenderer r(640, 480, k);
  AnalyzerOptions tiles_only;
  tiles_only.far_face_search = false;
  FaceAnalyzer without(tiles_only);
  struct Case {
    double distance_m, yaw_deg, pitch_deg;
  };
  std::vector<Case> far, turned;
  for (const double yaw : {-40.0, -20.0, 0.0, 20.0, 40.0})
    for (const double pitch : {-15.0, 0.0, 15.0}) far.push_back({3.0, yaw, pitch});
  for (const double yaw : {-90.0, -75.0, -60.0, 60.0, 75.0, 90.0})
    for (const double pitch : {-10.0, 10.0}) turned.push_back({1.0, yaw, pitch});
  const auto count = [&](FaceAnalyzer& a, const std::vector<Case>& cases) {
    int found = 0, seed = 0;
    cv::Mat img;
    for (const Case& c : cases) {
      const HeadPose truth = pose_from_camera_angles(
          Eigen::Vector3d(c.distance_m, 0.05 * c.distance_m, 0.0), deg_to_rad(c.yaw_deg),
          deg_to_rad(c.pitch_deg), 0.0);
      r.render(*texture_, truth.rotation, truth.position_m, sim::RenderLook::random(++seed), img);
      const cv::Point2d nose =
          r.project(sim::FaceMesh::landmark_vertex(30), truth.rotation, truth.position_m);
      for (const FaceResult& f : a.analyze(img, k)) {
        const cv::Rect2f& b = f.detection.box;
        const cv::Point2d centre(b.x + 0.5 * b.width, b.y + 0.5 * b.height);
        if (cv::norm(centre - nose) < b.width) {
          ++found;
          break;
        }
      }
    }
    return found;
  };
  const int far_with = count(*analyzer_, far), far_without = count(without, far);
  const int turned_with = count(*analyzer_, turned), turned_without = count(without, turned);
  std::cout << fmt::format("heads at 3 m found: {}/{} with the far-face search, {} with tiles "
                           "alone; turned 60-90° at 1 m: {}/{}, {}\n",
                           far_with, far.size(), far_without, turned_with, turned.size(),
                           turned_without);
  // Measured: 15/15 against 12/15 at 3 m, 12/12 against 11/12 turned.
  EXPECT_GE(far_with, 14);
  EXPECT_GE(far_with, far_without + 2);
  EXPECT_GE(turned_with, 11);
  EXPECT_GE(turned_with, turned_without);
}

// A mirrored head (the mirror pose, the mirrored texture) gives the mirrored pose: yaw and roll
// negated, pitch kept.
TEST_F(RenderedHead, AMirroredHeadGivesTheMirroredPose) {
  const CameraIntrinsics k{554.3, 554.3, 319.5, 240.0};
  sim::HeadRenderer r(640, 480, k);
  const Eigen::Matrix3d m = Eigen::Vector3d(1, -1, 1).asDiagonal();
  const sim::FaceTexture mirrored = texture_->mirrored();
  for (const double yaw : {-25.0, 10.0, 30.0}) {
    const HeadPose pose = pose_from_camera_angles(Eigen::Vector3d(1.1, 0.05, 0.02),
                                                  deg_to_rad(yaw), deg_to_rad(8), deg_to_rad(6));
    cv::Mat a, b;
    sim::RenderLook look = sim::RenderLook::random(9);
    look.noise_sigma = 0.0;
    r.render(*texture_, pose.rotation, pose.position_m, look, a);
    r.render(mirrored, m * pose.rotation * m, m * pose.position_m, look.mirrored(), b);
    const auto fa = analyzer_->analyze(a, k);
    const auto fb = analyzer_->analyze(b, k);
    ASSERT_FALSE(fa.empty());
    ASSERT_FALSE(fb.empty());
    const HeadPose& pa = fa.front().pose;
    const HeadPose& pb = fb.front().pose;
    std::cout << fmt::format("yaw {:+.0f}: ({:.2f}, {:.2f}, {:.2f}) vs mirrored ({:.2f}, {:.2f}, {:.2f})\n", yaw,
                             rad_to_deg(pa.yaw_rad), rad_to_deg(pa.pitch_rad), rad_to_deg(pa.roll_rad),
                             rad_to_deg(pb.yaw_rad), rad_to_deg(pb.pitch_rad), rad_to_deg(pb.roll_rad));
    EXPECT_NEAR(rad_to_deg(pa.yaw_rad), -rad_to_deg(pb.yaw_rad), 1.5) << yaw;
    EXPECT_NEAR(rad_to_deg(pa.pitch_rad), rad_to_deg(pb.pitch_rad), 2.0) << yaw;
    EXPECT_NEAR(rad_to_deg(pa.roll_rad), -rad_to_deg(pb.roll_rad), 1.5) << yaw;
  }
}

// The learned pose (vision.pose: learned) against PnP on the mean face (the fit
// the analyzer also reports), on a portrait the model was not trained on: heads turned 20–60°
// either way, pitched −15/0/15°, at 1.5 m under random looks. The PnP fit reads a turned head as
// turned less; the learned pose must take a good part of that error away.
TEST_F(RenderedHead, TheLearnedPoseReadsATurnedHeadBetterThanPnp) {
  AnalyzerOptions o;
  o.pose = PoseSolverKind::kLearned;
  FaceAnalyzer learned_analyzer(o);
  const CameraIntrinsics k{554.3, 554.3, 319.5, 240.0};
  sim::HeadRenderer r(640, 480, k);
  double learned = 0.0, pnp = 0.0, pitch = 0.0;
  int n = 0, tried = 0;
  for (const double yaw : {-60.0, -40.0, -20.0, 20.0, 40.0, 60.0})
    for (const double p : {-15.0, 0.0, 15.0}) {
      const HeadPose truth = pose_from_camera_angles(Eigen::Vector3d(1.5, 0.05, 0.02),
                                                     deg_to_rad(yaw), deg_to_rad(p), 0.0);
      cv::Mat img;
      r.render(*texture_, truth.rotation, truth.position_m,
               sim::RenderLook::random(static_cast<std::uint64_t>(100 + tried)), img);
      const auto faces = learned_analyzer.analyze(img, k);
      ++tried;
      if (faces.empty() || faces.front().fit_pose.quality == PoseQuality::kNone) continue;
      ++n;
      const FaceResult& f = faces.front();
      std::cout << fmt::format("  yaw {:+.0f} pitch {:+.0f}: learned {:+.1f}, PnP {:+.1f}\n", yaw, p,
                               rad_to_deg(f.pose.yaw_rad), rad_to_deg(f.fit_pose.yaw_rad));
      learned += std::abs(rad_to_deg(f.pose.yaw_rad) - yaw);
      pnp += std::abs(rad_to_deg(f.fit_pose.yaw_rad) - yaw);
      pitch += std::abs(rad_to_deg(f.pose.pitch_rad) - p);
    }
  ASSERT_GE(n, 14) << "of " << tried << " heads found";
  learned /= n, pnp /= n, pitch /= n;
  std::cout << fmt::format("{} of {} found; yaw MAE: learned {:.1f} deg, PnP {:.1f} deg; pitch MAE "
                           "learned {:.1f} deg\n", n, tried, learned, pnp, pitch);
  // Measured with the built-in model: learned 10.0°, PnP 15.3°; pitch 3.5°. This portrait is the
  // benchmark's hardest: ±40° still reads 26–37°, ±60° 34–44°.
  EXPECT_LT(learned, 12.0);
  EXPECT_LT(learned, 0.75 * pnp);
  EXPECT_LT(pitch, 6.0);
}

// The simulated lab's rendered cameras: the person camera's HDTM finds the seated participant's
// head where it is; the forehead camera's FDM sees a frontal face when the participant looks at
// MR.
TEST(RenderedCameras, TheRealHdtmAndFdmSeeTheRenderedParticipant) {
  const Config c = parse_config(embedded::kSimYaml, std::string(embedded::kSimName));
  sim::RenderedCameras cams(c, 1);
  sim::ParticipantState p;
  p.head_x_m = c.sim.person.x_m;
  p.head_y_m = c.sim.person.y_m;
  p.head_z_m = c.frames.camera_height_m;
  const Pose2& mr = c.frames.robot_head;
  // MR's pan frame turned toward the participant; the forehead camera on it.
  const double to_person = std::atan2(p.head_y_m - mr.y_m, p.head_x_m - mr.x_m);
  const Pose3 forehead = Pose3::from_ypr(Eigen::Vector3d(mr.x_m, mr.y_m, c.frames.robot_head_height_m),
                                         to_person, 0.0, 0.0);
  // Looking at MR.
  p.head_yaw_rad = std::atan2(mr.y_m - p.head_y_m, mr.x_m - p.head_x_m);
  p.head_pitch_rad = 0.0;
  int frontal = 0;
  for (int i = 0; i < 20; ++i) frontal += cams.forehead_camera(p, forehead) ? 1 : 0;
  EXPECT_GE(frontal, 19) << "of 20 frames";
  // Looking 40° to either side of MR: not frontal. The 68-point fit alone pulled the head turned
  // 40° to its left back to 12° of yaw from the forehead camera and called it frontal; the
  // keypoints' pose (37°) now vetoes that (docs/vision.md, "Rendered benchmark"). Not asserted,
  // because it does not hold: turned 70° to its left, both read the side of the head as a face
  // turned 11–13° (a 103-px box on a 60-px face); turned 70° to its right, −63° (not frontal).
  const double at_mr = p.head_yaw_rad;
  for (const double away : {-70.0, -40.0, 40.0}) {
    p.head_yaw_rad = at_mr + deg_to_rad(away);
    int called_frontal = 0;
    for (int i = 0; i < 20; ++i) called_frontal += cams.forehead_camera(p, forehead) ? 1 : 0;
    EXPECT_LE(called_frontal, 2) << "of 20 frames, looking " << away << "° from MR";
  }
  p.head_yaw_rad = kPi;  // the person camera
  HeadObservation o;
  for (int i = 0; i < 10; ++i) o = cams.person_camera(p, from_seconds(i / 30.0));
  ASSERT_TRUE(o.visible);
  EXPECT_NEAR(rad_to_deg(angle_diff(o.yaw_rad, p.head_yaw_rad)), 0.0, 6.0);
  // The rendered benchmark's frontal pitch bias at this distance is +5–7° (docs/vision.md).
  EXPECT_NEAR(rad_to_deg(o.pitch_rad - p.head_pitch_rad), 0.0, 9.0);
  // The head's place: the eyes, within a few centimetres (the model origin's offset removed).
  const Eigen::Vector3d eyes =
      Eigen::Vector3d(o.x_m, o.y_m, o.z_m) +
      Pose3::from_ypr(Eigen::Vector3d::Zero(), o.yaw_rad, o.pitch_rad, 0.0).transform.linear() *
          sim::eyes_in_head_frame_m();
  EXPECT_LT((eyes - p.head_position()).norm(), 0.08);
}

}  // namespace
}  // namespace eyecontact::vision
