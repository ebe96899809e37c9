// raymcl-map transform-poses IN.tum OUT.tum: a TUM trajectory of a recording into the frame of
// the map fused from it with --gravity or --up floor (--transform), or started at a true pose
// (--anchor, for dead-reckoned VO); optionally its error against ground truth
// (tools/map/README.md).
#include <algorithm>
#include <cmath>
#include <iostream>

#include "atomic_output_file.hpp"
#include "frame_reader.hpp"
#include "map_command_line.hpp"
#include "map_commands.hpp"
#include "raymcl/service/trajectory_metrics.hpp"
#include "rigid_transform_file.hpp"
#include "text_format.hpp"

namespace po = boost::program_options;

namespace raymcl::map_tool {

namespace {

/// Poses are matched in time within this (interpolated between samples up to twice as far apart).
constexpr std::int64_t kMaxGapUs = 50'000;

std::vector<service::StampedPose> sorted_by_time(std::vector<service::StampedPose> poses) {
  std::stable_sort(poses.begin(), poses.end(),
                   [](const auto& a, const auto& b) { return a.utime < b.utime; });
  return poses;
}

}  // namespace

int run_transform_poses(const std::vector<std::string>& args) {
  po::options_description options("options");
  options.add_options()("transform", po::value<std::string>(),
                        "4x4 rigid transform T_out_in (raymcl-map fuse's MAP.transform.txt)")(
      "inverse", "apply the inverse of --transform (from the map frame back into the recording's)")(
      "anchor", po::value<std::string>(),
      "... or move the trajectory so that its first pose is this TUM trajectory's pose at that "
      "time (dead-reckoned VO, e.g. raymcl-vo --tum-out, from the true start)")(
      "gt", po::value<std::string>(), "print the error of the result against this TUM trajectory");
  po::variables_map vm;
  if (!parse_command(
          "transform-poses",
          "IN.tum OUT.tum (--transform FILE [--inverse] | --anchor GT.tum) [--gt GT.tum]", options,
          {"IN", "OUT"}, args, vm))
    return 0;
  if (vm.count("transform") == vm.count("anchor"))
    throw UsageError("transform-poses: give --transform FILE or --anchor GT.tum (one of them)");
  if (vm.count("inverse") && !vm.count("transform"))
    throw UsageError("transform-poses: --inverse goes with --transform");
  const std::string in_path = vm["IN"].as<std::string>();
  const auto poses = service::read_tum(in_path);
  Pose3d T = Pose3d::Identity();
  if (vm.count("transform")) {
    T = recording::read_rigid_transform(vm["transform"].as<std::string>());
    if (vm.count("inverse")) T = T.inverse();
  } else {
    const std::string anchor_path = vm["anchor"].as<std::string>();
    const auto anchor = sorted_by_time(service::read_tum(anchor_path));
    Pose3d T_anchor = Pose3d::Identity();
    if (!service::interpolate_pose(anchor, poses.front().utime, kMaxGapUs, T_anchor))
      throw std::runtime_error(anchor_path + ": no pose at the first time of " + in_path +
                               " (t = " + recording::seconds_text(poses.front().utime) + ")");
    T = T_anchor * poses.front().T_map_cam.inverse();
  }
  const auto moved = recording::transform_poses(poses, T);
  const std::string out_path = vm["OUT"].as<std::string>();
  tools::AtomicOutputFile out(out_path);
  out.write([&](const std::string& path) { service::write_tum(path, moved); });
  out.commit();
  std::cout << out_path << ": " << poses.size() << " poses\n";
  if (vm.count("gt")) {
    const auto truth = sorted_by_time(service::read_tum(vm["gt"].as<std::string>()));
    std::vector<service::StampedEstimate> estimates;
    for (const auto& p : moved) estimates.push_back({p.utime, p.T_map_cam, Matrix6d::Zero(), 0.0});
    service::MetricsOptions metrics;
    metrics.max_gap_us = kMaxGapUs;
    const auto errors = service::frame_errors(estimates, truth, metrics);
    if (errors.empty())
      throw std::runtime_error(vm["gt"].as<std::string>() + ": no pose at the times of " + in_path);
    std::vector<double> translation, rotation;
    double square_sum = 0.0;
    for (const auto& e : errors) {
      translation.push_back(e.translation_m);
      rotation.push_back(e.rotation_deg);
      square_sum += e.translation_m * e.translation_m;
    }
    std::cout << tools::format(
        "error vs ground truth over %zu poses: median %.3f m, RMS %.3f m, final %.3f m, median "
        "rotation %.2f deg\n",
        errors.size(), service::median_of(translation),
        std::sqrt(square_sum / static_cast<double>(errors.size())), errors.back().translation_m,
        service::median_of(rotation));
  }
  return 0;
}

}  // namespace raymcl::map_tool
