// The HDTM on rendered heads (sim::HeadRenderer) textured from the packaged portraits: where the
// landmarks land against the vertices they stand for, and the pose of mirrored heads.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "eyecontact/sim/head_benchmark.hpp"
#include "eyecontact/sim/head_renderer.hpp"
#include "eyecontact/vision/face_analyzer.hpp"
#include "eyecontact/vision/head_pose.hpp"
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

TEST_F(RenderedHead, DiagnoseLandmarks) {
  const CameraIntrinsics k = CameraIntrinsics::from_hfov(640, 480, deg_to_rad(60.0));
  sim::HeadRenderer r(640, 480, k);
  cv::Mat img;
  for (double yaw : {0.0, -30.0, -45.0}) {
    const HeadPose truth = pose_from_camera_angles(Eigen::Vector3d(1.0, 0, 0), deg_to_rad(yaw), 0, 0);
    r.render(*texture_, truth.rotation, truth.position_m, sim::RenderLook::flat(), img);
    const auto faces = analyzer_->analyze(img, k);
    ASSERT_FALSE(faces.empty());
    const FaceResult& f = faces.front();
    std::cout << fmt::format("yaw {}: est yaw {:.1f} pitch {:.1f} roll {:.1f} reproj {:.2f}\n", yaw,
                             rad_to_deg(f.pose.yaw_rad), rad_to_deg(f.pose.pitch_rad),
                             rad_to_deg(f.pose.roll_rad), f.pose.reprojection_px);
    {
      const cv::Rect2f b = analyzer_->landmark_box(f.detection);
      cv::Point2f c(0, 0);
      for (int i = 17; i < 68; ++i) c += f.landmarks[i];
      c *= 1.0f / 51.0f;
      cv::Point2f cv(0, 0);
      for (const ModelPoint& p : dlib68_model_points())
        cv += cv::Point2f(r.project(sim::FaceMesh::landmark_vertex(p.index), truth.rotation, truth.position_m));
      cv *= 1.0f / 16.0f;
      std::cout << fmt::format("  box {:.1f},{:.1f} {:.1f}x{:.1f}; inner centroid rel ({:.3f},{:.3f}); rigid vertex centroid rel ({:.3f},{:.3f})\n",
        b.x, b.y, b.width, b.height, (c.x - b.x) / b.width, (c.y - b.y) / b.height, (cv.x - b.x) / b.width, (cv.y - b.y) / b.height);
    }
    for (const ModelPoint& p : dlib68_model_points()) {
      const int v = sim::FaceMesh::landmark_vertex(p.index);
      const cv::Point2d q = r.project(v, truth.rotation, truth.position_m);
      const cv::Point2f l = f.landmarks[p.index];
      std::cout << fmt::format("  lm {:2d} v{:3d}: dlib ({:.1f},{:.1f}) vertex ({:.1f},{:.1f}) d=({:+.1f},{:+.1f}) model-vertex gap {:.4f}\n",
                               p.index, v, l.x, l.y, q.x, q.y, l.x - q.x, l.y - q.y,
                               (p.head_m - sim::FaceMesh::vertex_head_m(v)).norm());
    }
  }
}

}  // namespace
}  // namespace eyecontact::vision
