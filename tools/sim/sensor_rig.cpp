#include "sensor_rig.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "number_list.hpp"
#include "platform.hpp"
#include "usage_error.hpp"

namespace po = boost::program_options;

namespace raymcl::sim {

namespace {

/// `mount` turned about body Z by `yaw_deg`: the same camera, facing another way.
Pose3d turned(const Pose3d& mount, double yaw_deg) {
  Pose3d R = Pose3d::Identity();
  R.linear() =
      Eigen::AngleAxisd(yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return R * mount;
}

RigCamera parse_camera(const std::string& text) {
  const auto colon = text.find(':');
  if (colon == std::string::npos || colon == 0)
    throw tools::UsageError("--camera: expected CHANNEL:X,Y,Z,ROLL,PITCH,YAW, got '" + text + "'");
  const std::vector<double> v = parse_numbers("camera", text.substr(colon + 1), 6, 6);
  if (Eigen::Vector3d(v[0], v[1], v[2]).norm() > 10.0)
    throw tools::UsageError("--camera: the camera must be within 10 m of the body");
  return {text.substr(0, colon), mount_from_xyz_rpy_deg({v[0], v[1], v[2], v[3], v[4], v[5]})};
}

}  // namespace

po::options_description rig_flags() {
  po::options_description d("camera rig (several depth cameras on the body)");
  // clang-format off
  d.add_options()(
      "rig", po::value<std::string>(),
      "front-back: a second camera on KINECT_FRAME_BACK, the --mount turned 180 deg about body "
      "Z; front-left-right: two more on KINECT_FRAME_LEFT/RIGHT, turned +-90 deg")(
      "camera", po::value<std::vector<std::string>>()->composing(),
      "CHANNEL:X,Y,Z,ROLL,PITCH,YAW: one more camera on CHANNEL with this T_body_cam (m, deg; "
      "the --mount convention); repeatable")(
      "rig-sync", "the rig's frames at the primary camera's times (default: spread over the "
      "frame period)")(
      "rig-config", po::value<std::string>(),
      "write the localizer's cameras: list (YAML) for this rig to this file");
  // clang-format on
  return d;
}

RigOptions parse_rig_flags(const po::variables_map& vm, const Pose3d& primary_mount,
                           const std::string& primary_channel) {
  RigOptions rig;
  if (vm.count("rig")) {
    const std::string preset = vm["rig"].as<std::string>();
    if (preset == "front-back") {
      rig.extra.push_back({"KINECT_FRAME_BACK", turned(primary_mount, 180.0)});
    } else if (preset == "front-left-right") {
      rig.extra.push_back({"KINECT_FRAME_LEFT", turned(primary_mount, 90.0)});
      rig.extra.push_back({"KINECT_FRAME_RIGHT", turned(primary_mount, -90.0)});
    } else {
      throw tools::UsageError("--rig: expected front-back or front-left-right, got '" + preset +
                              "'");
    }
  }
  if (vm.count("camera"))
    for (const std::string& text : vm["camera"].as<std::vector<std::string>>())
      rig.extra.push_back(parse_camera(text));
  std::vector<std::string> channels{primary_channel};
  for (const RigCamera& camera : rig.extra) {
    if (camera.channel.size() >= 64)
      throw tools::UsageError("--camera: channel names must have 1 to 63 characters");
    for (const std::string& c : channels)
      if (c == camera.channel)
        throw tools::UsageError("--camera: channel " + camera.channel + " is used twice");
    channels.push_back(camera.channel);
  }
  rig.synchronised = vm.count("rig-sync") > 0;
  if (vm.count("rig-config")) rig.config_out = vm["rig-config"].as<std::string>();
  if (rig.synchronised && rig.extra.empty())
    throw tools::UsageError("--rig-sync: give --rig or --camera");
  return rig;
}

std::int64_t rig_frame_utime(const RigOptions& rig, std::size_t j, std::int64_t utime,
                             std::int64_t period_us) {
  if (rig.synchronised) return utime;
  const auto n = static_cast<std::int64_t>(rig.extra.size()) + 1;
  return utime + (static_cast<std::int64_t>(j) + 1) * period_us / n;
}

std::string rig_config_yaml(const RigOptions& rig, const std::string& primary_channel,
                            const Pose3d& primary_mount, const Intrinsics& k) {
  std::ostringstream out;
  out << "# The camera rig raymcl-sim rendered (docs/README.md \"Configuration\", cameras:).\n"
      << "# Camera 0 is the one the VO (KINECT_REL_ODOMETRY) follows.\n"
      << "cameras:\n";
  const auto camera = [&](const std::string& channel, const Pose3d& T_body_cam) {
    const std::array<double, 6> m = mount_to_xyz_rpy_deg(T_body_cam);
    char line[512];
    std::snprintf(line, sizeof line,
                  "  - channel: %s\n    intrinsics: [%d, %d, %.10g, %.10g, %.10g, %.10g]\n"
                  "    T_body_cam: {xyz: [%.10g, %.10g, %.10g], rpy_deg: [%.10g, %.10g, %.10g]}\n",
                  channel.c_str(), k.width, k.height, k.fx, k.fy, k.cx, k.cy, m[0], m[1], m[2],
                  m[3], m[4], m[5]);
    out << line;
  };
  camera(primary_channel, primary_mount);
  for (const RigCamera& c : rig.extra) camera(c.channel, c.T_body_cam);
  return out.str();
}

}  // namespace raymcl::sim
