// Mounts use the localizer config's convention: --mount X,Y,Z,R,P,Y composes T_body_cam exactly
// as camera.T_body_cam {xyz, rpy_deg} does in a raymcl.yaml.
#include <gtest/gtest.h>

#include "platform.hpp"
#include "raymcl/service/localizer_config.hpp"

using namespace raymcl;
using namespace raymcl::sim;

namespace {

Pose3d config_mount(const std::string& xyz, const std::string& rpy) {
  service::LocalizerConfig config;
  service::apply_localizer_yaml(
      "camera:\n  T_body_cam:\n    xyz: [" + xyz + "]\n    rpy_deg: [" + rpy + "]\n", "test", "",
      config);
  return config.T_body_cam;
}

}  // namespace

TEST(Platform, MountIsTheConfigsTBodyCam) {
  for (const std::array<double, 6>& m : {std::array<double, 6>{0, 0, 0, -90, 0, -90},
                                         std::array<double, 6>{0.1, -0.05, 0.6, -110, 5, -90},
                                         std::array<double, 6>{-0.3, 0.2, 1.1, 20, -35, 170}}) {
    const Pose3d T = mount_from_xyz_rpy_deg(m);
    const auto str = [](double a, double b, double c) {
      return std::to_string(a) + ", " + std::to_string(b) + ", " + std::to_string(c);
    };
    const Pose3d expected = config_mount(str(m[0], m[1], m[2]), str(m[3], m[4], m[5]));
    EXPECT_LT((T.matrix() - expected.matrix()).cwiseAbs().maxCoeff(), 1e-15);
    // Back to numbers: the same rotation.
    const Pose3d again = mount_from_xyz_rpy_deg(mount_to_xyz_rpy_deg(T));
    EXPECT_LT((again.matrix() - T.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(Platform, DefaultMountIsTheLocalizersDefault) {
  EXPECT_TRUE(default_T_body_cam().isApprox(service::LocalizerConfig().T_body_cam, 0.0));
  // The config's rpy_deg (-90, 0, -90) is the same rotation up to rounding.
  EXPECT_TRUE(default_T_body_cam().isApprox(mount_from_xyz_rpy_deg({0, 0, 0, -90, 0, -90}), 1e-15));
  // Optical Z (viewing direction) along body +X, optical −Y (image up) along body +Z.
  const Eigen::Matrix3d R = default_T_body_cam().linear();
  EXPECT_TRUE(R.col(2).isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_TRUE((-R.col(1)).isApprox(Eigen::Vector3d::UnitZ()));
}

TEST(Platform, TiltRecipeInTheReadmeLooksDownAndRolls) {
  // README: rpy_deg (-90 - θ, φ, -90) is the default camera pitched θ down about the body's Y
  // axis, then rolled φ about its X (forward) axis: Rx(φ)·Ry(θ)·R_body_optical.
  const double theta = 20 * M_PI / 180, phi = 5 * M_PI / 180;
  const Eigen::Matrix3d R = mount_from_xyz_rpy_deg({0, 0, 0.8, -110, 5, -90}).linear();
  const Eigen::Matrix3d expected = (Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitX()) *
                                    Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY()))
                                       .toRotationMatrix() *
                                   R_body_optical();
  EXPECT_LT((R - expected).cwiseAbs().maxCoeff(), 1e-12);
  const Eigen::Vector3d view = R.col(2);  // optical Z in the body: forward and down
  EXPECT_NEAR(-view.z(), std::sin(theta) * std::cos(phi), 1e-12);
  EXPECT_GT(view.x(), 0.9);
  const Eigen::Vector3d right = R.col(0);  // optical X: the image's right side dips by φ
  EXPECT_NEAR(std::asin(-right.z()), phi, 1e-12);
}

TEST(Platform, RobotCameraHeightAndReach) {
  PlatformOptions p;
  p.kind = PlatformKind::kRobot;
  p.body_height_m = 0.15;
  p.T_body_cam = mount_from_xyz_rpy_deg({0.3, -0.4, 0.65, -110, 5, -90});
  EXPECT_DOUBLE_EQ(robot_camera_height(p), 0.8);
  EXPECT_DOUBLE_EQ(mount_reach(p), 0.5);
}
