#pragma once
/// \file sim_options.hpp
/// Everything raymcl-sim is told on its command line, parsed and range-checked.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "raymcl/camera_model.hpp"
#include "raymcl/kinect_noise.hpp"
#include "raymcl/mesh_io.hpp"
#include "raymcl/surface_texture.hpp"
#include "usage_error.hpp"

namespace raymcl::sim {

using tools::UsageError;

/// How a generated path chooses where to go.
enum class PathKind {
  kRandom,  ///< Random goals anywhere in the reachable free space.
  kTour,    ///< A loop through waypoints spread evenly over the reachable free space.
};

/// What a dropped-out VO update looks like on the bus.
enum class DropoutStyle {
  kMissing,  ///< Not published at all.
  kInvalid,  ///< Published with an identity delta and a status other than ESTIMATE_VALID.
};

struct SimOptions {
  // Map.
  std::string map_path;                ///< --map: mesh of the building (any assimp format).
  MeshLoadOptions mesh;                ///< --scale, --up-axis.

  // Trajectory: a TUM file, or a generated path.
  std::string trajectory_path;         ///< --trajectory: TUM file of camera poses; empty = generate.
  PathKind path = PathKind::kRandom;   ///< --path random|tour.
  double length_m = 20.0;              ///< --length: generated path length (m).
  double speed_mps = 0.6;              ///< --speed: walking speed along a generated path (m/s).
  double turn_rate_deg = 60.0;         ///< --turn-rate: turning in place at waypoints (deg/s).
  double camera_height_min_m = 1.0;    ///< --camera-height H1,H2: camera height range above the
  double camera_height_max_m = 1.8;    ///<   floor, also the free-space clearance tested.
  double margin_m = 0.4;               ///< --margin: minimum horizontal clearance from any surface (m).
  double wobble = 1.0;                 ///< --wobble: scale of the hand-held wobble (0 = none).
  int frames = 0;                      ///< --frames: number of frames; 0 = the whole path/trajectory.
  double rate_hz = 0.0;                ///< --rate: sensor rate (Hz); 0 = 10 for files, 30 with --publish.
  bool rate_given = false;             ///< --rate was on the command line (resamples a TUM file).
  std::int64_t start_utime = 1'000'000'000;  ///< --start-utime: time of the first generated frame (µs).

  // Camera and depth noise.
  Intrinsics intrinsics;               ///< --intrinsics W,H,FX,FY,CX,CY.
  std::uint64_t seed = 1;              ///< --seed: keys every random stream of the run.
  KinectNoiseParams noise;             ///< --noise, --hole-fraction, --min-range, --max-range,
                                       ///< --max-incidence, --disparity-sigma.
  bool rgb = true;                     ///< false with --no-rgb.
  SurfaceTextureOptions texture{SurfaceTextureKind::kNoise};  ///< --texture none|noise,
                                       ///< --texture-contrast: brightness pattern on every surface.

  // Visual odometry.
  double vo_sigma_trans_m = 0.005;     ///< --vo-noise-trans: per-step σ of each translation axis (m).
  double vo_sigma_rot_deg = 0.2;       ///< --vo-noise-rot: per-step σ of each rotation axis (deg).
  double vo_drift_scale = 0.0;         ///< --vo-drift S[,Y]: translation scale bias (0.01 = 1 % long).
  double vo_drift_yaw_deg_per_m = 0.0;  ///< --vo-drift S,Y: heading bias (deg per metre travelled).
  double vo_dropout = 0.0;             ///< --vo-dropout: probability that an update drops out.
  DropoutStyle vo_dropout_style = DropoutStyle::kInvalid;  ///< --vo-dropout-status missing|<status>.
  std::int8_t vo_dropout_status = 2;   ///< Status of an invalid update (ESTIMATE_INSUFFICIENT_FEATURES).

  // Outputs.
  std::string out_log;                 ///< --out-log: LCM log file.
  bool publish = false;                ///< --publish: live on the bus at the sensor rate.
  std::string lcm_url;                 ///< --lcm-url: provider for --publish ("" = LCM default).
  std::string tum_dir;                 ///< --tum-dir: TUM RGB-D dataset folder.
  std::string gt_tum;                  ///< --gt-tum: ground-truth camera poses, TUM format.
  std::string cloud_dir;               ///< --cloud-dir: one PCD per frame.
  std::string channel_frame = "KINECT_FRAME";      ///< --channel-frame.
  std::string channel_vo = "KINECT_REL_ODOMETRY";  ///< --channel-vo.
  std::string channel_gt = "GROUND_TRUTH";         ///< --channel-gt.
  int threads = 0;                     ///< --threads: worker threads (0 = all cores).
  bool quiet = false;                  ///< --quiet: no progress bar, no summary.
};

/// Parses argv. Returns nothing when --help was printed (to `help_out`); throws UsageError.
std::optional<SimOptions> parse_sim_options(int argc, const char* const* argv, std::string& help_out);

}  // namespace raymcl::sim
