#include <gtest/gtest.h>

#include "eyecontact/core/geometry.hpp"

namespace eyecontact {
namespace {

TEST(Geometry, DegRadRoundTrip) {
  EXPECT_DOUBLE_EQ(deg_to_rad(180.0), kPi);
  EXPECT_DOUBLE_EQ(rad_to_deg(kPi / 2), 90.0);
  EXPECT_NEAR(rad_to_deg(deg_to_rad(-47.0)), -47.0, 1e-12);
}

TEST(Geometry, WrapAngleIntoHalfOpenInterval) {
  EXPECT_NEAR(wrap_angle(3 * kPi), kPi, 1e-12);      // +pi stays +pi
  EXPECT_NEAR(wrap_angle(-kPi), kPi, 1e-12);         // -pi maps to +pi
  EXPECT_NEAR(wrap_angle(deg_to_rad(270)), deg_to_rad(-90), 1e-12);
  EXPECT_NEAR(wrap_angle(deg_to_rad(-190)), deg_to_rad(170), 1e-12);
  EXPECT_NEAR(wrap_angle(0.25), 0.25, 1e-15);
  for (double a = -20.0; a < 20.0; a += 0.37) {
    const double w = wrap_angle(a);
    EXPECT_GT(w, -kPi);
    EXPECT_LE(w, kPi);
    EXPECT_NEAR(std::sin(w), std::sin(a), 1e-9);
    EXPECT_NEAR(std::cos(w), std::cos(a), 1e-9);
  }
}

TEST(Geometry, AngleDiffIsShortestWay) {
  EXPECT_NEAR(angle_diff(deg_to_rad(170), deg_to_rad(-170)), deg_to_rad(-20), 1e-12);
  EXPECT_NEAR(angle_diff(deg_to_rad(-170), deg_to_rad(170)), deg_to_rad(20), 1e-12);
}

TEST(Geometry, Pose2MapsLocalPointsToRoom) {
  // A laser at (1, 2) facing +y: a point 1 m ahead of it is at (1, 3) in the room.
  const Pose2 laser{1.0, 2.0, kPi / 2};
  const Eigen::Vector2d p = laser.to_parent({1.0, 0.0});
  EXPECT_NEAR(p.x(), 1.0, 1e-12);
  EXPECT_NEAR(p.y(), 3.0, 1e-12);
  EXPECT_NEAR(laser.heading_to_parent(kPi), -kPi / 2, 1e-12);
}

TEST(Geometry, Pose3YawPitchConventions) {
  // The convention: yaw positive to the left (CCW from above), pitch positive looking up.
  const Pose3 head = Pose3::from_ypr({0, 0, 1.2}, deg_to_rad(30), deg_to_rad(10), deg_to_rad(5));
  EXPECT_NEAR(rad_to_deg(head.yaw_rad()), 30.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(head.pitch_rad()), 10.0, 1e-9);
  EXPECT_GT(head.forward().y(), 0.0);  // turned left = towards +y
  EXPECT_GT(head.forward().z(), 0.0);  // looking up
  // Composition: a camera turned by 90 deg sees a head looking along its own x as room +y.
  const Pose3 camera = Pose3::from_ypr({2, 0, 1}, kPi / 2, 0, 0);
  const Pose3 in_room = camera * Pose3::from_ypr({1, 0, 0}, 0, 0, 0);
  EXPECT_NEAR(in_room.position().x(), 2.0, 1e-12);
  EXPECT_NEAR(in_room.position().y(), 1.0, 1e-12);
  EXPECT_NEAR(rad_to_deg(in_room.yaw_rad()), 90.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(direction_pitch_rad({1, 0, 1})), 45.0, 1e-9);
}

}  // namespace
}  // namespace eyecontact
