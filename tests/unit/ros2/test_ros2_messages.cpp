// The ROS 2 bridge's functional core: names, stamps, rotations, scans, frames, records, inputs.
#include <gtest/gtest.h>

#include <cmath>

#include "eyecontact/core/geometry.hpp"
#include "eyecontact/ros2/bridge.hpp"
#include "eyecontact/ros2/messages.hpp"

namespace eyecontact::ros2 {
namespace {

TEST(Ros2Names, TopicsFollowRos2sMapping) {
  EXPECT_EQ(dds_topic("/", "scan"), "rt/scan");
  EXPECT_EQ(dds_topic("/", kTfTopic), "rt/tf");
  EXPECT_EQ(dds_topic("/robot1", "scan"), "rt/robot1/scan");
  EXPECT_EQ(dds_topic("/lab/robot1", kBodyTopic), "rt/lab/robot1/eyecontact/body");
}

TEST(Ros2Stamps, WallTimeAsRosTime) {
  EXPECT_EQ(to_time(Nanos{1'700'000'000'123'456'789LL}), (Time{1'700'000'000, 123'456'789}));
  EXPECT_EQ(to_time(Nanos{-5}), (Time{0, 0}));
  EXPECT_EQ(to_time(Nanos{std::numeric_limits<std::int64_t>::max()}).sec,
            std::numeric_limits<std::int32_t>::max());
  EXPECT_EQ(from_time(Time{12, 5}).count(), 12'000'000'005LL);
}

TEST(Ros2Stamps, SessionClockMapsToWallTime) {
  // Session clock 100 s at origin 90 s, wall 1'700'000'000 s at that moment.
  const StampMap m = make_stamp_map(Nanos{90'000'000'000LL}, Nanos{100'000'000'000LL},
                                    Nanos{1'700'000'000'000'000'000LL});
  EXPECT_EQ(m.of_session(Nanos{100'000'000'000LL}), (Time{1'700'000'000, 0}));
  EXPECT_EQ(m.of_session(Nanos{100'250'000'000LL}), (Time{1'700'000'000, 250'000'000}));
  // Record t = 0 is the origin, 10 s before "now".
  EXPECT_EQ(m.of_record_t(0.0), (Time{1'699'999'990, 0}));
  EXPECT_EQ(m.of_record_t(1.5), (Time{1'699'999'991, 500'000'000}));
  EXPECT_EQ(m.session_of(Time{1'700'000'001, 0}).count(), 101'000'000'000LL);
}

TEST(Ros2Rotations, YawPitchRollRoundTrip) {
  for (double yaw : {-3.0, -1.2, 0.0, 0.4, 2.9})
    for (double pitch : {-1.0, -0.2, 0.0, 0.3, 1.2})
      for (double roll : {-0.5, 0.0, 0.7}) {
        double y = 0, p = 0, r = 0;
        ypr_from_quaternion(quaternion_from_ypr(yaw, pitch, roll), y, p, r);
        EXPECT_NEAR(y, yaw, 1e-9);
        EXPECT_NEAR(p, pitch, 1e-9);
        EXPECT_NEAR(r, roll, 1e-9);
      }
}

TEST(Ros2Rotations, YawAboutZAndPitchUpIsNegativeAboutY) {
  const Quaternion q = quaternion_from_ypr(kPi / 2, 0, 0);
  EXPECT_NEAR(q.z, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(q.w, std::sqrt(0.5), 1e-12);
  // Raising the head 30°: a rotation of −30° about y (x forward, z up: +y rotation tips x down).
  const Quaternion up = quaternion_from_ypr(0, deg_to_rad(30), 0);
  EXPECT_NEAR(up.y, -std::sin(deg_to_rad(15)), 1e-12);
  EXPECT_NEAR(up.x, 0, 1e-12);
  EXPECT_NEAR(up.z, 0, 1e-12);
}

LaserScan urg_scan() {
  LaserScan s;
  s.stamp = Nanos{5'000'000'000LL};
  s.first_step = 44;
  s.count = 682;  // 44 … 725, the URG-04LX's measuring range
  for (std::size_t i = 0; i < s.count; ++i) s.ranges_mm[i] = static_cast<std::uint16_t>(1000 + i);
  s.ranges_mm[0] = 0;   // "nothing within range"
  s.ranges_mm[1] = 19;  // an error code
  s.ranges_mm[2] = 20;  // the shortest distance
  return s;
}

TEST(Ros2Scan, UrgStepsAsLaserScan) {
  const StampMap m = make_stamp_map(Nanos{0}, Nanos{0}, Nanos{1'000'000'000'000'000'000LL});
  LaserScanMsg msg;
  encode_scan(urg_scan(), ScanGeometry{}, m, msg);
  EXPECT_EQ(msg.header.frame_id, "laser");
  EXPECT_EQ(msg.header.stamp, (Time{1'000'000'005, 0}));
  const double step = 2 * kPi / 1024;
  EXPECT_FLOAT_EQ(msg.angle_increment, static_cast<float>(step));
  EXPECT_FLOAT_EQ(msg.angle_min, static_cast<float>((44 - 384) * step));  // −119.5°
  EXPECT_FLOAT_EQ(msg.angle_max, static_cast<float>((725 - 384) * step));  // +119.9°
  EXPECT_FLOAT_EQ(msg.angle_min + msg.angle_increment * 681, msg.angle_max);
  EXPECT_FLOAT_EQ(msg.scan_time, 0.1F);
  EXPECT_FLOAT_EQ(msg.time_increment, 0.1F / 1024);
  EXPECT_FLOAT_EQ(msg.range_min, 0.02F);
  EXPECT_FLOAT_EQ(msg.range_max, 5.6F);
  ASSERT_EQ(msg.ranges.size(), 682U);
  EXPECT_TRUE(std::isnan(msg.ranges[0]));
  EXPECT_TRUE(std::isnan(msg.ranges[1]));
  EXPECT_FLOAT_EQ(msg.ranges[2], 0.020F);
  EXPECT_FLOAT_EQ(msg.ranges[681], 1.681F);
}

TEST(Ros2Scan, ReusesItsBuffer) {
  LaserScanMsg msg;
  msg.ranges.reserve(LaserScan::kMaxSteps);
  const float* before = msg.ranges.data();
  LaserScan s = urg_scan();
  encode_scan(s, ScanGeometry{}, StampMap{}, msg);
  s.count = 10;
  encode_scan(s, ScanGeometry{}, StampMap{}, msg);
  EXPECT_EQ(msg.ranges.data(), before);
  EXPECT_EQ(msg.ranges.size(), 10U);
}

TEST(Ros2Frames, TreeFromTheConfigAndThePtu) {
  FramesConfig f;
  f.laser = {0.5, -0.25, kPi / 2};
  f.robot_head = {0.79, 1.13, kPi};
  const auto v = frames_tf(f, 0.0, deg_to_rad(30), deg_to_rad(10), Time{7, 8});
  ASSERT_EQ(v.size(), 5U);
  const std::pair<std::string_view, std::string_view> edges[] = {
      {"room", "laser"},
      {"room", "person_camera"},
      {"room", "robot_head_base"},
      {"robot_head_base", "robot_head_pan"},
      {"robot_head_pan", "robot_head_tilt"}};
  for (std::size_t i = 0; i < v.size(); ++i) {
    EXPECT_EQ(v[i].header.frame_id, edges[i].first);
    EXPECT_EQ(v[i].child_frame_id, edges[i].second);
    EXPECT_EQ(v[i].header.stamp, (Time{7, 8}));
  }
  EXPECT_DOUBLE_EQ(v[0].translation.x, 0.5);
  EXPECT_DOUBLE_EQ(v[0].translation.y, -0.25);
  EXPECT_DOUBLE_EQ(v[0].translation.z, f.laser_height_m);
  EXPECT_NEAR(v[0].rotation.z, std::sin(kPi / 4), 1e-12);
  EXPECT_DOUBLE_EQ(v[2].translation.x, 0.79);
  EXPECT_NEAR(v[3].rotation.z, std::sin(deg_to_rad(15)), 1e-12);
  EXPECT_NEAR(v[4].rotation.y, -std::sin(deg_to_rad(5)), 1e-12);  // tilt up
}

const StampMap kMap = make_stamp_map(Nanos{0}, Nanos{0}, Nanos{1'000'000'000'000'000'000LL});

TEST(Ros2Records, Body) {
  const auto m = encode_record(
      R"({"t":0.3,"type":"body","id":1,"x":1.209,"y":0.004,"theta_deg":-108.9,"distance":1.209,"confidence":0.652,"target":true})",
      kMap, 1.2);
  const auto* b = std::get_if<BodyMsg>(&m);
  ASSERT_NE(b, nullptr);
  EXPECT_EQ(b->header.frame_id, "room");
  EXPECT_EQ(b->header.stamp, (Time{1'000'000'000, 300'000'000}));
  EXPECT_EQ(b->id, 1U);
  EXPECT_DOUBLE_EQ(b->pose.position.x, 1.209);
  EXPECT_DOUBLE_EQ(b->pose.position.y, 0.004);
  EXPECT_DOUBLE_EQ(b->pose.position.z, 1.2);
  EXPECT_NEAR(b->theta_rad, deg_to_rad(-108.9), 1e-12);
  EXPECT_NEAR(b->pose.orientation.z, std::sin(deg_to_rad(-108.9) / 2), 1e-12);
  EXPECT_DOUBLE_EQ(b->distance_m, 1.209);
  EXPECT_DOUBLE_EQ(b->confidence, 0.652);
  EXPECT_TRUE(b->target);
}

TEST(Ros2Records, HeadVisibleAndNot) {
  auto m = encode_record(
      R"({"t":1,"type":"head","visible":true,"yaw_deg":-80,"pitch_deg":10,"roll_deg":0,"x":1.2,"y":0,"z":1.2,"confidence":0.9})",
      kMap, 1.2);
  const auto* h = std::get_if<HeadPoseMsg>(&m);
  ASSERT_NE(h, nullptr);
  EXPECT_TRUE(h->visible);
  EXPECT_NEAR(h->yaw_rad, deg_to_rad(-80), 1e-12);
  EXPECT_NEAR(h->pitch_rad, deg_to_rad(10), 1e-12);
  EXPECT_DOUBLE_EQ(h->pose.position.z, 1.2);
  double y = 0, p = 0, r = 0;
  ypr_from_quaternion(h->pose.orientation, y, p, r);
  EXPECT_NEAR(y, deg_to_rad(-80), 1e-9);
  EXPECT_NEAR(p, deg_to_rad(10), 1e-9);
  m = encode_record(
      R"({"t":0,"type":"head","visible":false,"yaw_deg":null,"pitch_deg":null,"roll_deg":null,"x":null,"y":null,"z":null,"confidence":0})",
      kMap, 1.2);
  h = std::get_if<HeadPoseMsg>(&m);
  ASSERT_NE(h, nullptr);
  EXPECT_FALSE(h->visible);
  EXPECT_EQ(h->pose.position.x, 0.0);
  EXPECT_EQ(h->pose.orientation.w, 1.0);
}

TEST(Ros2Records, SituationWithUnknownAngles) {
  const auto m = encode_record(
      R"({"t":1.4,"type":"situation","situation":"OFOV","alpha_deg":null,"beta_deg":null,"theta_deg":128.74})",
      kMap, 1.2);
  const auto* s = std::get_if<SituationMsg>(&m);
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->situation, "OFOV");
  EXPECT_TRUE(std::isnan(s->alpha_rad));
  EXPECT_TRUE(std::isnan(s->beta_rad));
  EXPECT_NEAR(s->theta_rad, deg_to_rad(128.74), 1e-12);
}

TEST(Ros2Records, StateActionEpisodePtu) {
  auto m = encode_record(R"({"t":0,"type":"state","from":"IDLE","to":"OBSERVE"})", kMap, 1.2);
  ASSERT_NE(std::get_if<StateMsg>(&m), nullptr);
  EXPECT_EQ(std::get<StateMsg>(m).from_state, "IDLE");
  EXPECT_EQ(std::get<StateMsg>(m).to_state, "OBSERVE");
  m = encode_record(
      R"({"t":60.03,"type":"action","action":"HT","phase":"start","pan_deg":110.58,"speed_deg_s":120,"seq":1})",
      kMap, 1.2);
  ASSERT_NE(std::get_if<ActionMsg>(&m), nullptr);
  EXPECT_EQ(std::get<ActionMsg>(m).action, "HT");
  EXPECT_EQ(std::get<ActionMsg>(m).phase, "start");
  EXPECT_EQ(std::get<ActionMsg>(m).seq, 1U);
  m = encode_record(
      R"({"t":75.9,"type":"episode","outcome":"success","method":"M4","situation":"OFOV","actions":["HT","HS","RT"],"response_action":"RT","response_latency_s":2.0333,"gaze_time_s":null,"gaze_censored":false})",
      kMap, 1.2);
  const auto* e = std::get_if<EpisodeMsg>(&m);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->outcome, "success");
  EXPECT_EQ(e->actions, (std::vector<std::string>{"HT", "HS", "RT"}));
  EXPECT_EQ(e->response_action, "RT");
  EXPECT_DOUBLE_EQ(e->response_latency_s, 2.0333);
  EXPECT_TRUE(std::isnan(e->gaze_time_s));
  m = encode_record(R"({"t":1.2,"type":"ptu","pan_deg":90,"tilt_deg":-10,"moving":true})", kMap,
                    1.2);
  ASSERT_NE(std::get_if<PtuPosition>(&m), nullptr);
  EXPECT_NEAR(std::get<PtuPosition>(m).pan_rad, kPi / 2, 1e-12);
  EXPECT_NEAR(std::get<PtuPosition>(m).tilt_rad, deg_to_rad(-10), 1e-12);
}

TEST(Ros2Records, OthersAndGarbagePublishNothing) {
  for (const char* line : {R"({"t":0,"type":"truth"})", R"({"t":0,"type":"loop_stats"})",
                           R"({"type":"body"})", R"({"t":"x","type":"body"})", "not json", "",
                           R"([1,2])", R"({"t":1,"type":"ptu","pan_deg":null,"tilt_deg":0})"})
    EXPECT_TRUE(std::holds_alternative<std::monostate>(encode_record(line, kMap, 1.2))) << line;
}

TEST(Ros2Inputs, Overrides) {
  EXPECT_EQ(parse_override("next"), OperatorOverride::kForceNext);
  EXPECT_EQ(parse_override("abort"), OperatorOverride::kAbort);
  EXPECT_EQ(parse_override("Next"), std::nullopt);
  EXPECT_EQ(parse_override(""), std::nullopt);
}

TEST(Ros2Inputs, HeadPoseInTheRoomFrame) {
  const StampMap m = make_stamp_map(Nanos{0}, Nanos{10'000'000'000LL},
                                    Nanos{1'000'000'000'000'000'000LL});
  PoseStampedMsg p;
  p.header.frame_id = "room";
  p.header.stamp = Time{1'000'000'001, 500};
  p.pose.position = {1.2, 0.1, 1.25};
  p.pose.orientation = quaternion_from_ypr(deg_to_rad(-80), deg_to_rad(5), 0);
  const auto h = head_from_pose(p, m);
  ASSERT_TRUE(h);
  EXPECT_TRUE(h->visible);
  EXPECT_EQ(h->stamp.count(), 11'000'000'500LL);
  EXPECT_DOUBLE_EQ(h->x_m, 1.2);
  EXPECT_DOUBLE_EQ(h->z_m, 1.25);
  EXPECT_NEAR(h->yaw_rad, deg_to_rad(-80), 1e-9);
  EXPECT_NEAR(h->pitch_rad, deg_to_rad(5), 1e-9);
  EXPECT_DOUBLE_EQ(h->confidence, 1.0);

  std::string why;
  p.header.frame_id = "camera";
  EXPECT_FALSE(head_from_pose(p, m, &why));
  EXPECT_NE(why.find("'camera'"), std::string::npos);
  p.header.frame_id = "room";
  p.pose.orientation = {0, 0, 0, 0};
  EXPECT_FALSE(head_from_pose(p, m, &why));
  p.pose.orientation = {0, 0, 0, 1};
  p.pose.position.x = std::nan("");
  EXPECT_FALSE(head_from_pose(p, m, &why));
}

TEST(Ros2Cyclone, ConfigFollowsTheKeys) {
  Ros2Config c;
  std::string xml = cyclone_config(c);
  EXPECT_NE(xml.find("<NetworkInterface autodetermine=\"true\"/>"), std::string::npos);
  EXPECT_EQ(xml.find("AllowMulticast"), std::string::npos);
  EXPECT_EQ(xml.find("<Peers>"), std::string::npos);
  EXPECT_NE(xml.find("<ParticipantIndex>auto</ParticipantIndex>"), std::string::npos);
  c.interface = "lo";
  c.peers = "127.0.0.1, 10.0.0.8";
  xml = cyclone_config(c);
  EXPECT_NE(xml.find("<NetworkInterface name=\"lo\"/>"), std::string::npos);
  EXPECT_NE(xml.find("<AllowMulticast>false</AllowMulticast>"), std::string::npos);
  EXPECT_NE(xml.find("<Peers><Peer address=\"127.0.0.1\"/><Peer address=\"10.0.0.8\"/></Peers>"),
            std::string::npos);
  c.interface = "192.168.1.20";
  EXPECT_NE(cyclone_config(c).find("<NetworkInterface address=\"192.168.1.20\"/>"),
            std::string::npos);
}

}  // namespace
}  // namespace eyecontact::ros2
