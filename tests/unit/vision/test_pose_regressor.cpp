// The learned head pose (vision/pose_regressor.hpp): its features and outputs are exactly
// mirror-equivariant, the sight-relative angles invert, the model text round-trips and broken
// model files are refused, and the trainer learns a known function deterministically. Its
// accuracy on rendered heads is measured in test_rendered_head.cpp and by the benchmark.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>
#include <stdexcept>
#include <string>

#include "eyecontact/core/geometry.hpp"
#include "eyecontact/vision/head_pose.hpp"
#include "eyecontact/vision/landmarks.hpp"
#include "eyecontact/sim/pose_training.hpp"
#include "eyecontact/vision/pose_regressor.hpp"

namespace eyecontact::vision {
namespace {

struct Face {
  FaceBox box;
  std::array<cv::Point2f, 68> landmarks{};
  HeadPose fit, keypoints;
};

// A face-like set of points (not a real fit; what matters is that every input moves).
Face random_face(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Face f;
  for (auto& p : f.landmarks)
    p = cv::Point2f(static_cast<float>(320 + 40 * u(rng)), static_cast<float>(240 + 40 * u(rng)));
  // Eyes roughly level, the left eye (42–47) on the image's right.
  for (int i = 36; i < 42; ++i) f.landmarks[static_cast<std::size_t>(i)].x -= 30;
  for (int i = 42; i < 48; ++i) f.landmarks[static_cast<std::size_t>(i)].x += 30;
  f.box.box = cv::Rect2f(static_cast<float>(270 + 5 * u(rng)), static_cast<float>(190 + 5 * u(rng)),
                         100, 104);
  f.box.has_keypoints = true;
  for (auto& k : f.box.keypoints)
    k = cv::Point2f(static_cast<float>(320 + 40 * u(rng)), static_cast<float>(240 + 40 * u(rng)));
  f.fit = pose_from_camera_angles(Eigen::Vector3d(1.5, 0.1, 0.05), 0.3, 0.1, 0.05);
  f.keypoints = pose_from_camera_angles(Eigen::Vector3d(1.5, 0.1, 0.05), 0.5, -0.1, 0.0);
  return f;
}

// The same face in the image mirrored about x = (width − 1) / 2, labels swapped.
Face mirrored(const Face& f, float width) {
  Face m = f;
  const auto flip = [width](cv::Point2f p) { return cv::Point2f(width - 1.0f - p.x, p.y); };
  for (int i = 0; i < 68; ++i)
    m.landmarks[static_cast<std::size_t>(mirrored_landmark(i))] = flip(f.landmarks[static_cast<std::size_t>(i)]);
  constexpr int kSwap[] = {1, 0, 2, 3, 5, 4};
  for (int i = 0; i < 6; ++i)
    m.box.keypoints[static_cast<std::size_t>(kSwap[i])] = flip(f.box.keypoints[static_cast<std::size_t>(i)]);
  m.box.box.x = width - 1.0f - (f.box.box.x + f.box.box.width);
  // A pose's mirror image: y of the position and the yaw and roll change sign.
  const auto mirror_pose = [](const HeadPose& p) {
    return pose_from_camera_angles(Eigen::Vector3d(p.position_m.x(), -p.position_m.y(),
                                                   p.position_m.z()),
                                   -p.yaw_rad, p.pitch_rad, -p.roll_rad);
  };
  m.fit = mirror_pose(f.fit);
  m.keypoints = mirror_pose(f.keypoints);
  return m;
}

TEST(PoseRegressor, TheFeaturesOfAMirroredFaceAreTheMirroredFeatures) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const Face f = random_face(seed);
    const auto a = pose_features(f.box, f.landmarks, f.fit, f.keypoints);
    const Face m = mirrored(f, 640.0f);
    const auto b = pose_features(m.box, m.landmarks, m.fit, m.keypoints);
    ASSERT_TRUE(a && b);
    EXPECT_LT((mirror_features(a->x) - b->x).cwiseAbs().maxCoeff(), 1e-5) << "seed " << seed;
    EXPECT_NEAR(a->eye_roll_rad, -b->eye_roll_rad, 1e-6);
    // Mirroring twice is the identity, and the features do not depend on where the face is.
    EXPECT_LT((mirror_features(mirror_features(a->x)) - a->x).cwiseAbs().maxCoeff(), 1e-12);
    Face moved = f;
    for (auto& p : moved.landmarks) p += cv::Point2f(57.0f, -31.0f);
    for (auto& p : moved.box.keypoints) p += cv::Point2f(57.0f, -31.0f);
    moved.box.box.x += 57.0f, moved.box.box.y -= 31.0f;
    const auto c = pose_features(moved.box, moved.landmarks, moved.fit, moved.keypoints);
    EXPECT_LT((c->x - a->x).cwiseAbs().maxCoeff(), 1e-4);
  }
  // A fit collapsed onto one point has no features.
  Face f = random_face(9);
  for (auto& p : f.landmarks) p = cv::Point2f(100, 100);
  EXPECT_FALSE(pose_features(f.box, f.landmarks, f.fit, f.keypoints));
}

TEST(PoseRegressor, SightAnglesInvert) {
  for (const double yaw : {-1.4, -0.6, 0.0, 0.7, 1.5})
    for (const double pitch : {-0.5, 0.0, 0.4}) {
      const HeadPose p =
          pose_from_camera_angles(Eigen::Vector3d(2.0, -0.3, 0.2), yaw, pitch, 0.25);
      const SightAngles a = sight_angles_of(p);
      EXPECT_NEAR(a.yaw_rad, p.sight_yaw_rad, 1e-9);
      EXPECT_NEAR(a.pitch_rad, p.sight_pitch_rad, 1e-9);
      const HeadPose q = pose_from_sight_angles(p.position_m, a, PoseQuality::kFine);
      EXPECT_LT((q.rotation - p.rotation).cwiseAbs().maxCoeff(), 1e-9);
      EXPECT_NEAR(q.yaw_rad, yaw, 1e-9);
    }
}

TEST(PoseRegressor, TheBuiltInModelIsMirrorEquivariant) {
  const PoseRegressor& model = PoseRegressor::builtin();
  EXPECT_NE(model.provenance.find("--train-pose"), std::string::npos) << model.provenance;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const Face f = random_face(seed);
    const PoseFeatures a = *pose_features(f.box, f.landmarks, f.fit, f.keypoints);
    const PoseFeatures m{mirror_features(a.x), -a.eye_roll_rad};
    const SightAngles p = model.predict(a), q = model.predict(m);
    EXPECT_NEAR(p.yaw_rad, -q.yaw_rad, 1e-9);
    EXPECT_NEAR(p.pitch_rad, q.pitch_rad, 1e-9);
    EXPECT_NEAR(p.roll_rad, -q.roll_rad, 1e-9);
    EXPECT_TRUE(std::isfinite(p.yaw_rad) && std::isfinite(p.pitch_rad));
  }
}

TEST(PoseRegressor, TheModelTextRoundTripsAndBrokenModelsAreRefused) {
  const PoseRegressor& model = PoseRegressor::builtin();
  const std::string text = model.save();
  const PoseRegressor again = PoseRegressor::parse(text, "round trip");
  EXPECT_EQ(again.save(), text);
  const Face f = random_face(3);
  const PoseFeatures a = *pose_features(f.box, f.landmarks, f.fit, f.keypoints);
  EXPECT_NEAR(again.predict(a).yaw_rad, model.predict(a).yaw_rad, 1e-6);

  const auto refused = [](const std::string& t, const std::string& want) {
    try {
      PoseRegressor::parse(t, "bad.txt");
      ADD_FAILURE() << "accepted: " << want;
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("bad.txt"), std::string::npos) << what;
      EXPECT_NE(what.find(want), std::string::npos) << what;
    }
  };
  refused("something else\n", "not a model");
  refused(text.substr(0, text.size() / 2), "missing");
  std::string wrong = text;
  wrong.replace(wrong.find("features "), std::string("features ").size() + 3, "features 160");
  refused(wrong, "features");
  std::string nan = text;
  const auto at = nan.find('\n', nan.find("layers ")) + 1;
  nan.replace(at, 1, "nan ");
  refused(nan, "not finite");
}

TEST(PoseRegressor, TrainingLearnsAKnownFunctionDeterministically) {
  // Targets that are a smooth, mirror-consistent function of the features: yaw from the fit's
  // and the keypoints' sight yaw, pitch from the fit's pitch, a little roll from an asymmetry.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  const auto make = [&](int n) {
    std::vector<sim::PoseSample> s(static_cast<std::size_t>(n));
    for (auto& x : s) {
      for (int i = 0; i < kPoseFeatures; ++i) x.x(i) = g(rng);
      const int base = kPoseFeatures - 6;
      x.y = Eigen::Vector3d(0.6 * std::tanh(x.x(base) + 0.5 * x.x(base + 3)),
                            0.3 * x.x(base + 1), 0.05 * (x.x(2 * 36) + x.x(2 * 45)));
    }
    return s;
  };
  const std::vector<sim::PoseSample> train = make(3000), test = make(300);
  sim::PoseTrainOptions o;
  o.hidden = {16, 16};
  o.epochs = 60;
  o.use_points = true;
  sim::PoseTrainReport report;
  const PoseRegressor m = sim::train_pose_regressor(train, o, &report);
  EXPECT_EQ(report.samples, 3000);
  double sq = 0.0;
  for (const sim::PoseSample& s : test) {
    const Eigen::Vector3d e = m.raw(s.x) - s.y;
    sq += e.x() * e.x();
  }
  const double rmse_deg = rad_to_deg(std::sqrt(sq / static_cast<double>(test.size())));
  std::cout << "held-out yaw RMSE " << rmse_deg << " deg (target spread ≈ 20 deg)\n";
  EXPECT_LT(rmse_deg, 3.0);
  // Deterministic for a seed (a short run: the same arithmetic, fewer steps).
  sim::PoseTrainOptions brief = o;
  brief.epochs = 3;
  const std::vector<sim::PoseSample> few(train.begin(), train.begin() + 400);
  const std::string once = sim::train_pose_regressor(few, brief).save();
  EXPECT_EQ(sim::train_pose_regressor(few, brief).save(), once);
  brief.seed = 2;
  EXPECT_NE(sim::train_pose_regressor(few, brief).save(), once);
  EXPECT_THROW(sim::train_pose_regressor({}, o), std::invalid_argument);
  // Trained on the PnP poses only (the built-in model's way), the other inputs carry no weight,
  // and the yaw, a function of the poses, is still learned.
  o.use_points = false;
  const PoseRegressor poses = sim::train_pose_regressor(train, o);
  EXPECT_EQ(poses.layers.front().w.leftCols(kPoseFeatures - 6).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT(poses.layers.front().w.rightCols(6).cwiseAbs().maxCoeff(), 0.01);
  sq = 0.0;
  for (const sim::PoseSample& s : test) sq += std::pow(poses.raw(s.x).x() - s.y.x(), 2);
  EXPECT_LT(rad_to_deg(std::sqrt(sq / static_cast<double>(test.size()))), 3.0);
}

}  // namespace
}  // namespace eyecontact::vision
