// raymcl-sim's camera rig (tools/sim/sensor_rig.hpp): presets and --camera give each camera its
// channel and T_body_cam, bad flags are one-line usage errors naming the flag, the rig's frame
// times spread over the period, and --rig-config is a cameras: list the localizer reads back
// to the same mounts.
#include <gtest/gtest.h>

#include "platform.hpp"
#include "raymcl/service/localizer_config.hpp"
#include "raymcl/service/tum_trajectory.hpp"
#include "sensor_rig.hpp"
#include "usage_error.hpp"

using namespace raymcl;
using namespace raymcl::sim;
namespace po = boost::program_options;

namespace {

RigOptions parse(std::vector<std::string> args, const Pose3d& mount = default_T_body_cam()) {
  const po::options_description flags = rig_flags();
  std::vector<const char*> argv = {"raymcl-sim"};
  for (const auto& a : args) argv.push_back(a.c_str());
  po::variables_map vm;
  po::store(po::parse_command_line(static_cast<int>(argv.size()), argv.data(), flags), vm);
  po::notify(vm);
  return parse_rig_flags(vm, mount, "KINECT_FRAME");
}

std::string usage_error(std::vector<std::string> args) {
  try {
    parse(std::move(args));
  } catch (const tools::UsageError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(SensorRig, PresetsTurnThePrimaryMount) {
  const Pose3d mount = mount_from_xyz_rpy_deg({0.1, 0.0, 0.8, -100, 0, -90});
  const RigOptions back = parse({"--rig", "front-back"}, mount);
  ASSERT_EQ(back.extra.size(), 1u);
  EXPECT_EQ(back.extra[0].channel, "KINECT_FRAME_BACK");
  // Half a turn about body Z: behind the body origin, looking the other way, same height.
  EXPECT_TRUE(back.extra[0].T_body_cam.translation().isApprox(Eigen::Vector3d(-0.1, 0.0, 0.8)));
  const Eigen::Vector3d axis = mount.linear() * Eigen::Vector3d::UnitZ();
  EXPECT_TRUE((back.extra[0].T_body_cam.linear() * Eigen::Vector3d::UnitZ())
                  .isApprox(Eigen::Vector3d(-axis.x(), -axis.y(), axis.z()), 1e-12));
  const RigOptions sides = parse({"--rig", "front-left-right"}, mount);
  ASSERT_EQ(sides.extra.size(), 2u);
  EXPECT_EQ(sides.extra[0].channel, "KINECT_FRAME_LEFT");
  EXPECT_EQ(sides.extra[1].channel, "KINECT_FRAME_RIGHT");
  EXPECT_TRUE(sides.extra[0].T_body_cam.translation().isApprox(Eigen::Vector3d(0.0, 0.1, 0.8)));
}

TEST(SensorRig, CameraFlagsAddCamerasAndBadOnesNameTheFlag) {
  const RigOptions rig = parse({"--camera", "UP:0,0,1,0,0,0", "--camera", "SIDE:0,0.2,0,-90,0,0"});
  ASSERT_EQ(rig.extra.size(), 2u);
  EXPECT_EQ(rig.extra[0].channel, "UP");
  EXPECT_TRUE(rig.extra[1].T_body_cam.isApprox(mount_from_xyz_rpy_deg({0, 0.2, 0, -90, 0, 0})));
  EXPECT_EQ(usage_error({"--camera", "0,0,0,0,0,0"}),
            "--camera: expected CHANNEL:X,Y,Z,ROLL,PITCH,YAW, got '0,0,0,0,0,0'");
  EXPECT_NE(usage_error({"--camera", "A:1,2,3"}).find("--camera"), std::string::npos);
  EXPECT_EQ(usage_error({"--camera", "KINECT_FRAME:0,0,0,0,0,0"}),
            "--camera: channel KINECT_FRAME is used twice");
  EXPECT_EQ(usage_error({"--rig", "ring"}),
            "--rig: expected front-back or front-left-right, got 'ring'");
  EXPECT_EQ(usage_error({"--rig-sync"}), "--rig-sync: give --rig or --camera");
}

TEST(SensorRig, FrameTimesSpreadOverThePeriodUnlessSynchronised) {
  RigOptions rig = parse({"--rig", "front-left-right"});
  EXPECT_EQ(rig_frame_utime(rig, 0, 1'000'000, 99'000), 1'033'000);
  EXPECT_EQ(rig_frame_utime(rig, 1, 1'000'000, 99'000), 1'066'000);
  rig.synchronised = true;
  EXPECT_EQ(rig_frame_utime(rig, 1, 1'000'000, 99'000), 1'000'000);
  const Pose3d a = make_pose_rpy(0, 0, 0, 0, 0, 0), b = make_pose_rpy(1, 2, 0, 0, 0, 0.5);
  const Pose3d half = service::interpolate_pose(a, b, 0.5);  // rig frames between bodies
  EXPECT_TRUE(half.translation().isApprox(Eigen::Vector3d(0.5, 1.0, 0.0)));
  EXPECT_NEAR(Eigen::AngleAxisd(half.rotation()).angle(), 0.25, 1e-12);
}

TEST(SensorRig, RigConfigIsACamerasListWithTheSameMounts) {
  const Pose3d mount = mount_from_xyz_rpy_deg({0.1, 0.0, 0.8, -100, 0, -90});
  const RigOptions rig = parse({"--rig", "front-back"}, mount);
  const Intrinsics k{320, 240, 262.5, 262.5, 159.5, 119.5};
  service::LocalizerConfig config;
  service::apply_localizer_yaml(rig_config_yaml(rig, "KINECT_FRAME", mount, k), "rig.yaml", "",
                                config);
  ASSERT_EQ(config.cameras.size(), 2u);
  EXPECT_EQ(config.cameras[0].channel, "KINECT_FRAME");
  EXPECT_EQ(config.cameras[1].channel, "KINECT_FRAME_BACK");
  EXPECT_EQ(config.cameras[1].intrinsics.width, 320);
  EXPECT_TRUE(config.cameras[0].T_body_cam.isApprox(mount, 1e-9));
  EXPECT_TRUE(config.cameras[1].T_body_cam.isApprox(rig.extra[0].T_body_cam, 1e-9));
}
