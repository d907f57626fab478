#include "eyecontact/sim/sim_world.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "eyecontact/core/logging.hpp"
#include "eyecontact/core/record.hpp"
#include "eyecontact/sim/rendered_cameras.hpp"
#include "eyecontact/vision/head_tracker.hpp"

namespace eyecontact {

SimWorld::SimWorld(const Config& config, SharedScene& scene, Clock& clock)
    : room_(sim::SimRoomParams::from_config(config)),
      participant_(room_, sim::ParticipantParams::from_config(config)),
      head_sensor_(room_, sim::HeadSensorParams::from_config(config)),
      fdm_(room_, sim::FdmModelParams::from_config(config)),
      head_input_(vision::camera_pose_in_room(config)),
      scene_params_(sim::LaserSceneParams::from_config(config)),
      scene_(scene),
      clock_(clock),
      frame_(from_seconds(1.0 / config.loop.rate_hz)) {
  if (config.sim.camera == SimCamera::kRendered)
    rendered_ = std::make_unique<sim::RenderedCameras>(config, config.sim.seed);
}

SimWorld::~SimWorld() {
  if (dropped_frames_ > 0)
    logging::get("sim")->info("simulated cameras: {} frames passed unseen (the camera thread was "
                              "behind the clock)",
                              dropped_frames_);
}

void SimWorld::attach(LatestBox<SpeechHeard>& speech, LatestBox<EyesShown>& eyes,
                      LatestBox<GazeObservation>& gaze, RecordSink* records, Nanos origin) {
  speech_ = &speech;
  eyes_ = &eyes;
  gaze_ = &gaze;
  records_ = records;
  origin_ = origin;
}

bool SimWorld::read(HeadObservation& out, std::chrono::milliseconds timeout) {
  const Nanos now = clock_.now();
  if (!started_) {
    next_frame_ = now;
    started_ = true;
  }
  if (next_frame_ > now + timeout) {
    clock_.sleep_until(now + timeout);
    return false;
  }
  if (next_frame_ > now) clock_.sleep_until(next_frame_);
  // A frame or more behind: the missed frames pass unseen (see the header).
  while (clock_.now() - next_frame_ >= frame_) {
    step(next_frame_, nullptr);
    next_frame_ += frame_;
    ++dropped_frames_;
  }
  const Nanos stamp = next_frame_;
  next_frame_ += frame_;
  step(stamp, &out);
  return true;
}

void SimWorld::step(Nanos stamp, HeadObservation* out) {
  // What the robot's devices did, as the participant perceives it.
  const PanReading head = ptu_view_ ? ptu_view_(stamp) : PanReading{};
  if (speech_ != nullptr) speech_->take(heard_);
  if (eyes_ != nullptr) eyes_->take(shown_);
  sim::RobotOutputs seen_robot;
  seen_robot.now = stamp;
  seen_robot.pan_rad = head.pan_rad;
  seen_robot.pan_velocity_rad_s = head.velocity_rad_s;
  const Pose2& mr = room_.params().robot_head;
  const Eigen::Vector3d person = participant_.state().head_position();
  seen_robot.participant_pan_rad =
      angle_diff(std::atan2(person.y() - mr.y_m, person.x() - mr.x_m), mr.yaw_rad);
  seen_robot.speech_sounding = heard_.sounding;
  seen_robot.lid_closure = shown_.lid_closure;
  sim::ParticipantInput in;
  in.acting = perception_.perceive(seen_robot);
  in.robot_head_yaw_rad = room_.robot_head_yaw_rad(head.pan_rad);
  const double dt_s = to_seconds(frame_);
  // The participant sees the robot face them when the head points at their head.
  in.robot_faces_participant =
      room_.robot_faces(participant_.state().head_position(), in.robot_head_yaw_rad,
                        deg_to_rad(15.0));
  const sim::ParticipantState& truth = participant_.step(in, dt_s);
  const std::size_t n = sim::scene_people(truth, scene_params_, people_);
  scene_.set_ellipses(std::span<const scip::SceneEllipse>(people_.data(), n));
  if (records_ != nullptr && frames_++ % 3 == 0) {
    Record r = sim::make_truth_record(to_seconds(stamp - origin_), truth);
    records_->submit(r);
  }
  if (out == nullptr) return;  // a frame the cameras miss
  if (gaze_ != nullptr) {
    GazeObservation g;
    g.stamp = stamp;
    if (rendered_) {
      const Pose2 cam = fdm_.forehead_camera_pose(head.pan_rad);
      g.crossing = rendered_->forehead_camera(
          truth, Pose3::from_ypr(Eigen::Vector3d(cam.x_m, cam.y_m, room_.params().robot_head_height_m),
                                 cam.yaw_rad, 0.0, 0.0));
    } else {
      g.crossing = fdm_.frontal_face(truth, head.pan_rad);
    }
    g.confidence = g.crossing ? 1.0 : 0.0;
    gaze_->publish(g);
  }
  if (rendered_) {
    // The robot's own HDTM on the rendered frame: its observation, as the camera thread's.
    *out = rendered_->person_camera(truth, stamp);
    return;
  }
  const HeadObservation seen = head_sensor_.observe(truth, stamp, dt_s);
  vision::HeadDatagram d;
  d.seq = head_seq_++;
  d.frame = vision::HeadFrameId::kRoom;
  d.visible = seen.visible;
  d.x_m = seen.x_m;
  d.y_m = seen.y_m;
  d.z_m = seen.z_m;
  d.yaw_rad = seen.yaw_rad;
  d.pitch_rad = seen.pitch_rad;
  d.roll_rad = seen.roll_rad;
  d.confidence = seen.confidence;
  const std::string bytes = vision::encode_head_datagram(d);
  if (!head_input_.on_datagram(std::span<const char>(bytes.data(), bytes.size()), stamp, *out)) {
    // The encoder and the parser disagree: a bug, never a simulated fault. Say so loudly.
    throw std::logic_error(std::string("simulated head datagram rejected: ") +
                           std::string(vision::to_string(head_input_.last_error())));
  }
}

}  // namespace eyecontact
