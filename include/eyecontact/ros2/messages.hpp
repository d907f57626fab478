#pragma once
// The ROS 2 bridge's functional core (docs/ros2.md): eyecontact's data as ROS 2 messages and
// back, as plain values with no DDS in them. The shell (ros2/bridge.hpp) copies these into the
// DDS types that idlc generates from ros2/idl/ and writes them; every conversion, every stamp
// and every frame id is decided here, deterministically, and tested in tests/unit/ros2/.
//
// Stamps: a ROS 2 header stamp is wall time (builtin_interfaces/Time since the Unix epoch). The
// session's stamps are on the session clock (steady) and the record's `t` is seconds since the
// session origin; a StampMap, taken once when the bridge starts, relates the two clocks.
// Angles in radians, lengths in metres (ROS 2's REP 103), as inside eyecontact.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "eyecontact/behaviour/fsm.hpp"
#include "eyecontact/core/clock.hpp"
#include "eyecontact/core/config.hpp"
#include "eyecontact/core/observations.hpp"

namespace eyecontact::ros2 {

// Frame ids (docs/ros2.md, "Frames"). The room frame is the session's world frame (z up, x along
// the room's x); the laser's and the person camera's frames sit at their poses in frames.*, the
// robot head's base at frames.robot_head, then its pan joint (about z) and its tilt joint.
inline constexpr std::string_view kRoomFrame = "room";
inline constexpr std::string_view kLaserFrame = "laser";
inline constexpr std::string_view kCameraFrame = "person_camera";
inline constexpr std::string_view kHeadBaseFrame = "robot_head_base";
inline constexpr std::string_view kHeadPanFrame = "robot_head_pan";
inline constexpr std::string_view kHeadTiltFrame = "robot_head_tilt";

// Topics, relative to the namespace (ros2.namespace), without the DDS prefix.
inline constexpr std::string_view kScanTopic = "scan";
inline constexpr std::string_view kTfTopic = "tf";
inline constexpr std::string_view kBodyTopic = "eyecontact/body";
inline constexpr std::string_view kHeadTopic = "eyecontact/head";
inline constexpr std::string_view kSituationTopic = "eyecontact/situation";
inline constexpr std::string_view kStateTopic = "eyecontact/state";
inline constexpr std::string_view kActionTopic = "eyecontact/action";
inline constexpr std::string_view kEpisodeTopic = "eyecontact/episode";
inline constexpr std::string_view kOverrideTopic = "eyecontact/override";  // subscribed
inline constexpr std::string_view kHeadPoseInTopic = "eyecontact/head_pose_in";  // subscribed

// The DDS topic of a ROS 2 topic (ROS 2's name mapping): "rt" + namespace + "/" + name, the
// namespace "/" adding nothing: ("/", "scan") → "rt/scan"; ("/robot1", "scan") → "rt/robot1/scan".
std::string dds_topic(std::string_view name_space, std::string_view name);

struct Time {
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;
  bool operator==(const Time&) const = default;
};
// Wall time (ns since the Unix epoch) as a ROS 2 Time; before 1970 or past 2038 clamps.
Time to_time(Nanos wall);
Nanos from_time(const Time& t);

// Session clock ↔ wall clock, sampled together once: wall = session + offset.
struct StampMap {
  Nanos origin{0};        // the session's origin on the session clock (record t = 0)
  Nanos wall_offset{0};   // wall − session clock
  Time of_session(Nanos session_stamp) const { return to_time(session_stamp + wall_offset); }
  Time of_record_t(double t_s) const { return of_session(origin + from_seconds(t_s)); }
  Nanos session_of(const Time& t) const { return from_time(t) - wall_offset; }
};
StampMap make_stamp_map(Nanos origin, Nanos session_now, Nanos wall_now);

struct Header {
  Time stamp;
  std::string frame_id;
};
struct Vector3 {
  double x = 0.0, y = 0.0, z = 0.0;
};
struct Quaternion {
  double x = 0.0, y = 0.0, z = 0.0, w = 1.0;
};
struct Pose {
  Vector3 position;
  Quaternion orientation;
};
struct TransformStamped {
  Header header;
  std::string child_frame_id;
  Vector3 translation;
  Quaternion rotation;
};

// Rotation from intrinsic Z-Y-X angles (yaw about z, then pitch about y, then roll about x), and
// back. eyecontact's pitch is positive up (the head raised), ROS's rotation about y is positive
// down for a forward-looking x axis: pitch_up = −(rotation about y).
Quaternion quaternion_from_ypr(double yaw_rad, double pitch_up_rad, double roll_rad);
void ypr_from_quaternion(const Quaternion& q, double& yaw_rad, double& pitch_up_rad,
                         double& roll_rad);

// sensor_msgs/LaserScan. The URG-04LX's steps first_step .. first_step + count − 1 in the laser
// frame (x straight ahead, counter-clockwise positive); ranges in metres, NaN for the sensor's
// error codes (0..19 mm, REP 117: "erroneous") — a ROS consumer drops values outside
// range_min .. range_max; no intensities.
struct LaserScanMsg {
  Header header;
  float angle_min = 0, angle_max = 0, angle_increment = 0;
  float time_increment = 0, scan_time = 0;
  float range_min = 0, range_max = 0;
  std::vector<float> ranges;
};
struct ScanGeometry {
  int steps_per_rev = 1024;  // URG-04LX ARES
  int front_step = 384;      // AFRT
  double min_range_m = 0.020, max_range_m = 5.6;
  double scan_time_s = 0.1;  // 600 rpm
};
// `out.ranges` keeps its capacity (no allocation once it has held a full scan).
void encode_scan(const LaserScan& scan, const ScanGeometry& geometry, const StampMap& stamps,
                 LaserScanMsg& out);

// tf2_msgs/TFMessage: room → laser, room → person_camera, room → robot_head_base →
// robot_head_pan (the PTU's measured pan about z) → robot_head_tilt (its tilt, up positive).
std::vector<TransformStamped> frames_tf(const FramesConfig& frames, double camera_pitch_rad,
                                        double pan_rad, double tilt_rad, const Time& stamp);

// eyecontact_msgs (ros2/eyecontact_msgs/msg/*.msg), one per record type of events.jsonl.
struct BodyMsg {
  Header header;
  std::uint32_t id = 0;
  Pose pose;
  double theta_rad = 0, distance_m = 0, confidence = 0;
  bool target = false;
};
struct HeadPoseMsg {
  Header header;
  bool visible = false;
  Pose pose;
  double yaw_rad = 0, pitch_rad = 0, roll_rad = 0, confidence = 0;
};
struct SituationMsg {
  Header header;
  std::string situation;
  double alpha_rad = 0, beta_rad = 0, theta_rad = 0;  // NaN: null in the record
};
struct StateMsg {
  Header header;
  std::string from_state, to_state;
};
struct ActionMsg {
  Header header;
  std::uint32_t seq = 0;
  std::string action, phase;
};
struct EpisodeMsg {
  Header header;
  std::string outcome, method, situation;
  std::vector<std::string> actions;
  std::string response_action;
  double response_latency_s = 0, gaze_time_s = 0;  // NaN: null in the record
  bool gaze_censored = false;
};
// The PTU's measured position (`ptu` record): not a message of its own, it moves /tf.
struct PtuPosition {
  double t_s = 0, pan_rad = 0, tilt_rad = 0;
};
using RecordMessage = std::variant<std::monostate, BodyMsg, HeadPoseMsg, SituationMsg, StateMsg,
                                   ActionMsg, EpisodeMsg, PtuPosition>;

// One line of events.jsonl as the message the bridge publishes for it (monostate: a record
// type the bridge does not publish, or a line it cannot read). Heights: bodies at the laser's
// height (frames.laser_height_m), as the tracker sees them.
RecordMessage encode_record(std::string_view json_line, const StampMap& stamps,
                            double laser_height_m);

// What arrives from ROS 2. An override's action: "next" or "abort" (anything else: nullopt).
std::optional<OperatorOverride> parse_override(std::string_view action);
// A geometry_msgs/PoseStamped from a face tracker as the head observation the session uses
// (vision.source: ros2): frame_id must be "room" (else nullopt, and `why` says so); the stamp
// is mapped back to the session clock; visible, confidence 1.
struct PoseStampedMsg {
  Header header;
  Pose pose;
};
std::optional<HeadObservation> head_from_pose(const PoseStampedMsg& msg, const StampMap& stamps,
                                              std::string* why = nullptr);

}  // namespace eyecontact::ros2
