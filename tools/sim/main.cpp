// raymcl-sim: RGB-D simulator (SPEC §5, seed §1.5). From a mesh and a trajectory (a TUM file or
// a path generated through free space) renders 640×480 depth and colour with a Kinect noise
// model, simulates visual odometry, and writes an LCM log, publishes live, or writes a TUM RGB-D
// folder, ground truth and point clouds.
// Exit codes: 0 success, 1 a bad or unwritable file, 2 bad arguments.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "free_space_planner.hpp"
#include "ground_truth.hpp"
#include "lcm_output.hpp"
#include "path_generator.hpp"
#include "pcd_writer.hpp"
#include "progress_bar.hpp"
#include "raymcl/depth_renderer.hpp"
#include "raymcl/free_space.hpp"
#include "raymcl/kinect_noise.hpp"
#include "raymcl/map.hpp"
#include "raymcl/mesh_io.hpp"
#include "raymcl/parallel.hpp"
#include "raymcl/service/kinect_frame_encoder.hpp"
#include "raymcl/service/tum_trajectory.hpp"
#include "segment_clearance.hpp"
#include "sim_options.hpp"
#include "tum_dataset_writer.hpp"
#include "vo_simulator.hpp"

namespace {

using namespace raymcl;
using namespace raymcl::sim;
namespace fs = std::filesystem;

/// A bad or unwritable file (exit code 1); the message names it.
struct FileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Rendering reaches past any sensor range so the colour camera sees the far walls too; 65 m is
// the largest depth uint16 millimetres can carry.
constexpr float kRenderRange = 65.0f;

struct Trajectory {
  std::vector<std::int64_t> utimes;
  std::vector<Pose3d> T_map_cam;
  double length_m = 0.0;
};

Trajectory from_tum(const SimOptions& o) {
  std::vector<service::StampedPose> poses;
  try {
    poses = service::read_tum(o.trajectory_path);
  } catch (const std::exception& e) {
    throw FileError(e.what());
  }
  for (std::size_t i = 1; i < poses.size(); ++i)
    if (poses[i].utime <= poses[i - 1].utime)
      throw FileError(o.trajectory_path + ": timestamps must increase (line of t = " +
                      service::format_tum_line(poses[i].utime, poses[i].T_map_cam).substr(0, 17) + ")");
  Trajectory t;
  const std::size_t cap = o.frames > 0 ? static_cast<std::size_t>(o.frames) : SIZE_MAX;
  if (o.rate_given) {
    // Resampled at the sensor rate by interpolation (slerp) between the file's poses.
    const double step_us = 1e6 / o.rate_hz;
    const std::int64_t first = poses.front().utime, last = poses.back().utime;
    for (std::size_t k = 0; t.utimes.size() < cap; ++k) {
      const std::int64_t utime = first + static_cast<std::int64_t>(std::llround(k * step_us));
      if (utime > last) break;
      Pose3d T = Pose3d::Identity();
      service::interpolate_pose(poses, utime, INT64_MAX, T);
      t.utimes.push_back(utime);
      t.T_map_cam.push_back(T);
    }
  } else {
    for (std::size_t k = 0; k < poses.size() && k < cap; ++k) {
      t.utimes.push_back(poses[k].utime);
      t.T_map_cam.push_back(poses[k].T_map_cam);
    }
  }
  return t;
}

Trajectory generated(const SimOptions& o, const Map& map) {
  FreeSpaceOptions fs_options;
  fs_options.min_height = o.camera_height_min_m;
  fs_options.max_height = o.camera_height_max_m;
  fs_options.wall_margin = o.margin_m;
  fs_options.max_floor_drop = std::max(fs_options.max_floor_drop, o.camera_height_min_m);
  const FreeSpace free_space(map, fs_options);
  if (free_space.empty())
    throw FileError(o.map_path + ": no free space for a camera " + std::to_string(o.camera_height_min_m) + ".." +
                    std::to_string(o.camera_height_max_m) + " m above a floor with " + std::to_string(o.margin_m) +
                    " m clearance (--camera-height, --margin)");
  ClearanceOptions clearance_options;
  clearance_options.margin_m = o.margin_m;
  clearance_options.height_min_m = o.camera_height_min_m;
  clearance_options.height_max_m = o.camera_height_max_m;
  const SegmentClearance clearance(map, free_space, clearance_options);
  const FreeSpacePlanner planner(free_space, clearance);

  PathOptions p;
  p.kind = o.path;
  p.length_m = o.length_m;
  p.frames = o.frames;
  p.rate_hz = o.rate_hz;
  p.speed_mps = o.speed_mps;
  p.turn_rate_rad = o.turn_rate_deg * M_PI / 180.0;
  p.wobble.scale = o.wobble;
  p.wobble.height_min_m = o.camera_height_min_m;
  p.wobble.height_max_m = o.camera_height_max_m;
  p.seed = o.seed;
  GeneratedPath path;
  try {
    path = generate_path(planner, free_space, p);
  } catch (const std::runtime_error& e) {
    throw FileError(o.map_path + ": " + e.what());
  }
  Trajectory t;
  t.T_map_cam = std::move(path.T_map_cam);
  for (std::size_t k = 0; k < t.T_map_cam.size(); ++k)
    t.utimes.push_back(o.start_utime + static_cast<std::int64_t>(std::llround(k * 1e6 / o.rate_hz)));
  return t;
}

/// Fails early (before a long run) when an output file cannot be written.
void check_writable(const std::string& path) {
  std::ofstream probe(path, std::ios::app);
  if (!probe) throw FileError(path + ": cannot write");
}

int run(int argc, char** argv) {
  std::string help;
  const std::optional<SimOptions> parsed = parse_sim_options(argc, argv, help);
  if (!parsed) {
    std::cout << help;
    return 0;
  }
  const SimOptions& o = *parsed;
  const ThreadLimit thread_limit(o.threads);

  std::unique_ptr<Map> map;
  try {
    map = std::make_unique<Map>(load_mesh(o.map_path, o.mesh));
  } catch (const std::exception& e) {
    const std::string what = e.what();
    throw FileError(what.rfind(o.map_path, 0) == 0 ? what : o.map_path + ": " + what);
  }
  Trajectory trajectory = o.trajectory_path.empty() ? generated(o, *map) : from_tum(o);
  const int frames = static_cast<int>(trajectory.T_map_cam.size());
  for (int k = 1; k < frames; ++k)
    trajectory.length_m += (trajectory.T_map_cam[k].translation() - trajectory.T_map_cam[k - 1].translation()).norm();
  if (frames == 0) throw FileError(o.trajectory_path + ": no poses to render");

  // Outputs, opened before the work so that a bad path fails at once.
  std::vector<std::unique_ptr<LcmOutput>> lcm_outputs;
  if (!o.out_log.empty()) {
    try {
      lcm_outputs.push_back(std::make_unique<LcmLogOutput>(o.out_log));
    } catch (const std::runtime_error& e) {
      throw FileError(e.what());
    }
  }
  if (o.publish) {
    try {
      lcm_outputs.push_back(std::make_unique<LcmBusOutput>(o.lcm_url));
    } catch (const std::runtime_error& e) {
      throw UsageError(std::string("--lcm-url: ") + e.what());
    }
  }
  std::unique_ptr<TumDatasetWriter> tum;
  if (!o.tum_dir.empty()) {
    try {
      tum = std::make_unique<TumDatasetWriter>(o.tum_dir, o.intrinsics, o.rgb);
    } catch (const std::runtime_error& e) {
      throw FileError(e.what());
    }
  }
  if (!o.cloud_dir.empty()) {
    std::error_code error;
    fs::create_directories(o.cloud_dir, error);
    if (error) throw FileError(o.cloud_dir + ": cannot create: " + error.message());
  }
  if (!o.gt_tum.empty()) check_writable(o.gt_tum);

  DepthRendererOptions render_options;
  render_options.max_range = kRenderRange;
  render_options.normals = false;
  render_options.colors = o.rgb;
  render_options.texture = o.texture;
  const DepthRenderer renderer(*map, o.intrinsics, render_options);
  const KinectNoise noise(o.noise);
  VoNoiseOptions vo_options;
  vo_options.sigma_trans_m = o.vo_sigma_trans_m;
  vo_options.sigma_rot_rad = o.vo_sigma_rot_deg * M_PI / 180.0;
  vo_options.drift_scale = o.vo_drift_scale;
  vo_options.drift_yaw_rad_per_m = o.vo_drift_yaw_deg_per_m * M_PI / 180.0;
  vo_options.dropout = o.vo_dropout;
  vo_options.dropout_style = o.vo_dropout_style;
  vo_options.dropout_status = o.vo_dropout_status;
  vo_options.seed = o.seed;
  const VoSimulator vo(vo_options);
  const std::vector<bot_core::pose_t> ground_truth = ground_truth_messages(trajectory.utimes, trajectory.T_map_cam);

  RenderedImage image;
  std::vector<std::uint16_t> depth_mm(static_cast<std::size_t>(o.intrinsics.width) * o.intrinsics.height);
  ProgressBar progress(frames, !o.quiet);
  double simulate_seconds = 0.0;
  const auto wall_start = std::chrono::steady_clock::now();
  for (int k = 0; k < frames; ++k) {
    const std::int64_t utime = trajectory.utimes[k];
    const auto t0 = std::chrono::steady_clock::now();
    renderer.render(trajectory.T_map_cam[k], image);
    noise.apply(image.depth_m.data(), image.incidence_cos.data(), image.width, image.height,
                static_cast<std::uint64_t>(k), depth_mm.data());
    simulate_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::uint8_t* rgb = o.rgb ? image.rgb.data() : nullptr;

    if (o.publish) {
      // Live: frame k goes out at its own time after the first (the sensor rate).
      std::this_thread::sleep_until(wall_start + std::chrono::microseconds(utime - trajectory.utimes.front()));
    }
    if (!lcm_outputs.empty()) {
      const auto frame_bytes = encode_message(service::encode_kinect_frame(utime, image.width, image.height, depth_mm.data(), rgb));
      std::vector<std::uint8_t> vo_bytes;
      if (k > 0) {
        const auto update = vo.update(static_cast<std::uint64_t>(k), trajectory.utimes[k - 1], utime,
                                      trajectory.T_map_cam[k - 1], trajectory.T_map_cam[k]);
        if (update) vo_bytes = encode_message(*update);
      }
      const auto gt_bytes = encode_message(ground_truth[k]);
      for (auto& out : lcm_outputs) {
        try {
          out->write(o.channel_frame, utime, frame_bytes);
          if (!vo_bytes.empty()) out->write(o.channel_vo, utime, vo_bytes);  // after its frame, as a live VO
          out->write(o.channel_gt, utime, gt_bytes);
        } catch (const std::runtime_error& e) {
          throw FileError(e.what());
        }
      }
    }
    try {
      if (tum) tum->write(utime, depth_mm.data(), rgb, trajectory.T_map_cam[k]);
      if (!o.cloud_dir.empty())
        write_pcd(o.cloud_dir + "/" + TumDatasetWriter::stamp(utime) + ".pcd", o.intrinsics, depth_mm.data(), rgb);
    } catch (const std::runtime_error& e) {
      throw FileError(e.what());
    }
    progress.update(k + 1);
  }
  progress.finish();

  if (!o.gt_tum.empty()) {
    std::vector<service::StampedPose> poses;
    for (int k = 0; k < frames; ++k) poses.push_back({trajectory.utimes[k], trajectory.T_map_cam[k]});
    try {
      service::write_tum(o.gt_tum, poses);
    } catch (const std::runtime_error& e) {
      throw FileError(e.what());
    }
  }
  if (!o.quiet) {
    const double ms = 1e3 * simulate_seconds / frames;
    std::printf("raymcl-sim: %d frames %dx%d, %.1f m of trajectory; render + noise %.2f ms/frame (%.1f frames/s, %d threads)\n",
                frames, o.intrinsics.width, o.intrinsics.height, trajectory.length_m, ms, 1e3 / ms,
                o.threads > 0 ? o.threads : hardware_threads());
  }
  return 0;
}

/// One line: newlines inside a library's message would break the "one-line error" promise.
std::string one_line(std::string text) {
  std::replace(text.begin(), text.end(), '\n', ' ');
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const UsageError& e) {
    std::cerr << "raymcl-sim: " << one_line(e.what()) << "\n";
    return 2;
  } catch (const FileError& e) {
    std::cerr << "raymcl-sim: " << one_line(e.what()) << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "raymcl-sim: " << one_line(e.what()) << "\n";
    return 1;
  }
}
