// The UDP head-pose datagram: strict parsing (every rejection reason), encoding round trip, the
// receiver's ordering rules and the camera-frame conversion.
#include <gtest/gtest.h>

#include <string>

#include "eyecontact/vision/head_datagram.hpp"
#include "eyecontact/vision/head_pose.hpp"

namespace eyecontact::vision {
namespace {

DatagramError parse(const std::string& s, HeadDatagram* out = nullptr) {
  HeadDatagram d;
  const DatagramError e = parse_head_datagram(std::span<const char>(s.data(), s.size()), d);
  if (out) *out = d;
  return e;
}

const std::string kGood = "ECHEAD 1 42 room 1 1.2 0.05 1.15 175.5 -3.0 1.2 0.9\n";

TEST(HeadDatagram, ParsesTheDocumentedExample) {
  HeadDatagram d;
  ASSERT_EQ(parse(kGood, &d), DatagramError::kNone);
  EXPECT_EQ(d.seq, 42u);
  EXPECT_EQ(d.frame, HeadFrameId::kRoom);
  EXPECT_TRUE(d.visible);
  EXPECT_DOUBLE_EQ(d.x_m, 1.2);
  EXPECT_DOUBLE_EQ(d.z_m, 1.15);
  EXPECT_NEAR(rad_to_deg(d.yaw_rad), 175.5, 1e-12);
  EXPECT_NEAR(rad_to_deg(d.pitch_rad), -3.0, 1e-12);
  EXPECT_DOUBLE_EQ(d.confidence, 0.9);
  // The trailing newline is optional; an exponent is a number.
  EXPECT_EQ(parse("ECHEAD 1 0 camera 0 1e-3 0 2.5E1 0 0 0 0"), DatagramError::kNone);
}

TEST(HeadDatagram, RejectsEachKindOfMalformedInput) {
  const struct {
    std::string text;
    DatagramError want;
  } cases[] = {
      {"", DatagramError::kEmpty},
      {std::string(257, 'A'), DatagramError::kTooLong},
      {"ECHEAD 1 42 room 1 1.2 0.05 1.15 175.5 -3.0 1.2 0.9\r\n", DatagramError::kNotText},
      {"ECHEAD 1 42 room 1 1.2 0.05 1.15 175.5 -3.0 1.2 0.9\n\n", DatagramError::kNotText},
      {std::string("ECHEAD 1 42 room 1 1.2 0.05 1.15 175.5 -3.0 1.2 0.9\0", 53),
       DatagramError::kNotText},
      {"ECHEAD 1 42 room 1 1.2 0.05 1.15 175.5 -3.0 1.2 \xc3\xa9", DatagramError::kNotText},
      {"ECHEAD 1 42 room 1 1.2 0.05 1.15 175.5 -3.0 1.2", DatagramError::kFieldCount},
      {"ECHEAD 1 42 room 1 1.2 0.05 1.15 175.5 -3.0 1.2 0.9 7", DatagramError::kFieldCount},
      {"ECHEAD  1 42 room 1 1.2 0.05 1.15 175.5 -3.0 1.2 0.9", DatagramError::kFieldCount},
      {" ECHEAD 1 42 room 1 1.2 0.05 1.15 175.5 -3.0 1.2 0.9", DatagramError::kFieldCount},
      {"ECHEAD 1 42 room 1 1.2 0.05 1.15 175.5 -3.0 1.2 0.9 ", DatagramError::kFieldCount},
      {"ECHEAD\t1 42 room 1 1.2 0.05 1.15 175.5 -3.0 1.2 0.9", DatagramError::kNotText},
      {"echead 1 42 room 1 1.2 0.05 1.15 175.5 -3.0 1.2 0.9", DatagramError::kBadMagic},
      {"ECHEAD 2 42 room 1 1.2 0.05 1.15 175.5 -3.0 1.2 0.9", DatagramError::kBadVersion},
      {"ECHEAD 1 -1 room 1 1.2 0.05 1.15 175.5 -3.0 1.2 0.9", DatagramError::kBadSeq},
      {"ECHEAD 1 4294967296 room 1 1.2 0.05 1.15 175.5 -3.0 1.2 0.9", DatagramError::kBadSeq},
      {"ECHEAD 1 +4 room 1 1.2 0.05 1.15 175.5 -3.0 1.2 0.9", DatagramError::kBadSeq},
      {"ECHEAD 1 42 world 1 1.2 0.05 1.15 175.5 -3.0 1.2 0.9", DatagramError::kBadFrame},
      {"ECHEAD 1 42 room yes 1.2 0.05 1.15 175.5 -3.0 1.2 0.9", DatagramError::kBadVisible},
      {"ECHEAD 1 42 room 1 nan 0.05 1.15 175.5 -3.0 1.2 0.9", DatagramError::kBadNumber},
      {"ECHEAD 1 42 room 1 inf 0.05 1.15 175.5 -3.0 1.2 0.9", DatagramError::kBadNumber},
      {"ECHEAD 1 42 room 1 0x1p3 0.05 1.15 175.5 -3.0 1.2 0.9", DatagramError::kBadNumber},
      {"ECHEAD 1 42 room 1 +1.2 0.05 1.15 175.5 -3.0 1.2 0.9", DatagramError::kBadNumber},
      {"ECHEAD 1 42 room 1 1. 0.05 1.15 175.5 -3.0 1.2 0.9", DatagramError::kBadNumber},
      {"ECHEAD 1 42 room 1 .5 0.05 1.15 175.5 -3.0 1.2 0.9", DatagramError::kBadNumber},
      {"ECHEAD 1 42 room 1 1e 0.05 1.15 175.5 -3.0 1.2 0.9", DatagramError::kBadNumber},
      {"ECHEAD 1 42 room 1 1e999 0.05 1.15 175.5 -3.0 1.2 0.9", DatagramError::kBadNumber},
      {"ECHEAD 1 42 room 1 1.2 0.05 1.15 180.5 -3.0 1.2 0.9", DatagramError::kOutOfRange},
      {"ECHEAD 1 42 room 1 1.2 0.05 1.15 175.5 -90.1 1.2 0.9", DatagramError::kOutOfRange},
      {"ECHEAD 1 42 room 1 1.2 0.05 1.15 175.5 -3.0 1.2 1.01", DatagramError::kOutOfRange},
      {"ECHEAD 1 42 room 1 1.2 0.05 1.15 175.5 -3.0 1.2 -0.1", DatagramError::kOutOfRange},
      {"ECHEAD 1 42 room 1 100.5 0.05 1.15 175.5 -3.0 1.2 0.9", DatagramError::kOutOfRange},
  };
  for (const auto& c : cases) EXPECT_EQ(parse(c.text), c.want) << "input: " << c.text;
}

TEST(HeadDatagram, EncodeThenParseIsTheSameDatagram) {
  HeadDatagram d;
  d.seq = 4294967295u;
  d.frame = HeadFrameId::kCamera;
  d.visible = true;
  d.x_m = -1.25;
  d.y_m = 0.5;
  d.z_m = 99.0;
  d.yaw_rad = deg_to_rad(-179.5);
  d.pitch_rad = deg_to_rad(89.0);
  d.roll_rad = deg_to_rad(12.345);
  d.confidence = 1.0;
  HeadDatagram back;
  ASSERT_EQ(parse(encode_head_datagram(d), &back), DatagramError::kNone);
  EXPECT_EQ(back.seq, d.seq);
  EXPECT_EQ(back.frame, d.frame);
  EXPECT_NEAR(back.x_m, d.x_m, 1e-4);
  EXPECT_NEAR(back.yaw_rad, d.yaw_rad, deg_to_rad(1e-3));
  EXPECT_NEAR(back.roll_rad, d.roll_rad, deg_to_rad(1e-3));
}

bool feed(HeadDatagramReceiver& r, const std::string& s, HeadObservation& o) {
  return r.on_datagram(std::span<const char>(s.data(), s.size()), Nanos{123}, o);
}

TEST(HeadDatagramReceiver, DropsDuplicatesAndOldDatagramsAcceptsRestarts) {
  HeadDatagramReceiver r(Pose3{});
  HeadObservation o;
  EXPECT_TRUE(feed(r, "ECHEAD 1 5000 room 1 1 0 1 10 0 0 0.5", o));
  EXPECT_EQ(o.stamp, Nanos{123});  // the receiver's clock, not the sender's
  EXPECT_FALSE(feed(r, "ECHEAD 1 5000 room 1 1 0 1 10 0 0 0.5", o));  // duplicate
  EXPECT_FALSE(feed(r, "ECHEAD 1 4990 room 1 1 0 1 10 0 0 0.5", o));  // late
  EXPECT_TRUE(feed(r, "ECHEAD 1 5002 room 1 1 0 1 10 0 0 0.5", o));   // a gap is fine
  EXPECT_TRUE(feed(r, "ECHEAD 1 3 room 0 0 0 0 0 0 0 0", o));          // sender restarted
  EXPECT_FALSE(o.visible);
  EXPECT_FALSE(feed(r, "garbage", o));
  EXPECT_EQ(r.stats().received, 6u);
  EXPECT_EQ(r.stats().accepted, 3u);
  EXPECT_EQ(r.stats().out_of_order, 2u);
  EXPECT_EQ(r.stats().restarts, 1u);
  EXPECT_EQ(r.stats().malformed, 1u);
  EXPECT_EQ(r.stats().by_error[static_cast<std::size_t>(DatagramError::kFieldCount)], 1u);
}

TEST(HeadDatagramReceiver, RoomFramePassesThroughCameraFrameIsConverted) {
  // Camera at (1.5, 0, 1.2), looking back along −x (yaw 180°), as in the robot config.
  const Pose3 camera = Pose3::from_ypr({1.5, 0.0, 1.2}, kPi, 0.0, 0.0);
  HeadDatagramReceiver r(camera);
  HeadObservation o;
  ASSERT_TRUE(feed(r, "ECHEAD 1 1 room 1 0.3 0.1 1.1 20 -5 3 0.8", o));
  EXPECT_NEAR(o.x_m, 0.3, 1e-12);
  EXPECT_NEAR(rad_to_deg(o.yaw_rad), 20.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(o.pitch_rad), -5.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(o.roll_rad), 3.0, 1e-9);
  // A person 1.2 m in front of the camera, facing it squarely: in the room at x = 0.3, facing +x
  // (toward the camera), yaw 0.
  ASSERT_TRUE(feed(r, "ECHEAD 1 2 camera 1 1.2 0 0 0 0 0 0.8", o));
  EXPECT_NEAR(o.x_m, 0.3, 1e-9);
  EXPECT_NEAR(o.y_m, 0.0, 1e-9);
  EXPECT_NEAR(o.z_m, 1.2, 1e-9);
  EXPECT_NEAR(o.yaw_rad, 0.0, 1e-9);
  // Turned 30° toward their own left: in the room, counter-clockwise from +x.
  ASSERT_TRUE(feed(r, "ECHEAD 1 3 camera 1 1.2 0 0 30 10 0 0.8", o));
  EXPECT_NEAR(rad_to_deg(o.yaw_rad), 30.0, 1e-6);
  EXPECT_NEAR(rad_to_deg(o.pitch_rad), 10.0, 1e-6);
  // The same conversion as the camera pipeline's (head_pose.hpp).
  const HeadPose p = pose_from_camera_angles({1.2, 0, 0}, deg_to_rad(30), deg_to_rad(10), 0.0);
  const HeadObservation q = to_room(p, camera, Nanos{0}, 1.0);
  EXPECT_NEAR(q.yaw_rad, o.yaw_rad, 1e-9);
  EXPECT_NEAR(q.pitch_rad, o.pitch_rad, 1e-9);
  EXPECT_NEAR(q.x_m, o.x_m, 1e-9);
}

}  // namespace
}  // namespace eyecontact::vision
