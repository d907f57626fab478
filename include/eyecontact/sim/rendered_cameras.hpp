#pragma once
// `sim.camera: rendered` (`eyecontactd --sim --camera rendered`): the simulated lab's cameras draw
// the virtual participant's head each frame (HeadRenderer, textured from a packaged portrait
// chosen by the session seed), and the robot's own vision code runs on those images: the HDTM's
// HeadTracker on the person camera (frames.camera, vision.camera.*), the FDM's FaceAnalyzer on the
// forehead camera (frames.forehead_camera on MR's pan frame, vision.fdm.*). What reaches the
// daemon is what the real pipeline makes of the frame, not the pose-level model's truth + noise.
// Deterministic for a seed (rendering and vision are functions of their inputs); one thread.

#include <memory>
#include <optional>

#include <opencv2/core/mat.hpp>

#include "eyecontact/core/config.hpp"
#include "eyecontact/core/observations.hpp"
#include "eyecontact/sim/head_renderer.hpp"
#include "eyecontact/sim/participant.hpp"
#include "eyecontact/vision/face_analyzer.hpp"
#include "eyecontact/vision/head_tracker.hpp"

namespace eyecontact::sim {

// The eyes' midpoint in the head frame (the participant model's head position is the eyes'; the
// rendered head's origin is the mesh's): ≈ 3.5 cm in front of the origin and 2.6 cm above it.
Eigen::Vector3d eyes_in_head_frame_m();

class RenderedCameras {
 public:
  // Loads the vision models (vision::ModelError) and the participant's portrait through the
  // media plugin (std::runtime_error when neither plugin nor portrait can be had).
  RenderedCameras(const Config& config, std::uint64_t seed);
  ~RenderedCameras();

  // One person-camera frame: the HDTM's head observation (room frame).
  HeadObservation person_camera(const ParticipantState& truth, Nanos stamp);
  // One forehead-camera frame: whether the FDM sees a frontal face. `camera` is the forehead
  // camera's pose in the room.
  bool forehead_camera(const ParticipantState& truth, const Pose3& camera);

  const FaceTexture& texture() const { return texture_; }
  const cv::Mat& last_person_frame() const { return person_frame_; }

 private:
  FaceTexture texture_;
  Pose3 person_camera_pose_;
  vision::CameraIntrinsics person_k_, forehead_k_;
  HeadRenderer person_renderer_, forehead_renderer_;
  std::unique_ptr<vision::HeadTracker> tracker_;
  std::unique_ptr<vision::FaceAnalyzer> fdm_;
  RenderLook person_look_, forehead_look_;  // the session's (by seed); noise per frame
  cv::Mat person_frame_, forehead_frame_;
  std::uint64_t frames_ = 0;
  std::uint64_t seed_;
};

}  // namespace eyecontact::sim
