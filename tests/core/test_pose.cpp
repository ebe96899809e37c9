#include <gtest/gtest.h>

#include "raymcl/pose.hpp"

using namespace raymcl;

TEST(Pose, RpyRoundTrip) {
  const Eigen::Vector3d rpy = rotation_to_rpy(rpy_to_rotation(0.1, -0.2, 2.5));
  EXPECT_NEAR(rpy.x(), 0.1, 1e-12);
  EXPECT_NEAR(rpy.y(), -0.2, 1e-12);
  EXPECT_NEAR(rpy.z(), 2.5, 1e-12);
}

TEST(Pose, BodyOpticalLooksAlongBodyX) {
  // The optical Z axis expressed in body coordinates is body +X.
  const Eigen::Vector3d z_in_body = R_body_optical() * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR((z_in_body - Eigen::Vector3d::UnitX()).norm(), 0.0, 1e-15);
  EXPECT_NEAR(R_body_optical().determinant(), 1.0, 1e-15);
}

TEST(Pose, CameraYawOfLevelCamera) {
  Pose3d T = Pose3d::Identity();
  T.linear() = rpy_to_rotation(0, 0, 0.7) * R_body_optical();
  EXPECT_NEAR(camera_yaw(T), 0.7, 1e-12);
}

TEST(Pose, WrapAngle) {
  EXPECT_NEAR(wrap_angle(3 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrap_angle(-M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrap_angle(0.5), 0.5, 1e-15);
}
