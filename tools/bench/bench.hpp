#pragma once
/// \file bench.hpp
/// raymcl-bench: per-stage timing of whole particle-filter steps (README.md "Programs", Fallon et
/// al. figs 1.9/1.10).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "raymcl/camera_model.hpp"
#include "raymcl/cloud_scorer.hpp"
#include "raymcl/free_space.hpp"
#include "raymcl/map.hpp"
#include "raymcl/pose.hpp"

namespace raymcl::bench {

/// How the cloud is spread before each timed step.
enum class Spread {
  kTracking,    ///< Gaussian (BenchOptions::sigma) around the step's true pose.
  kGlobal,      ///< Uniform over the map's free space (ParticleFilter::init_global).
  kTrajectory,  ///< Gaussian (sigma) around every pose of the --poses trajectory, particle i
                ///< around pose i mod P: a multi-modal cloud where a camera really was.
};

const char* to_string(Spread spread);
/// "tracking", "global" or "trajectory"; throws std::invalid_argument otherwise.
Spread parse_spread(const std::string& text);

struct ImageSize {
  int width = 20;   ///< Likelihood image width W.
  int height = 15;  ///< Likelihood image height H.
};

/// "WxH" with both positive; throws std::invalid_argument naming the text otherwise.
ImageSize parse_image_size(const std::string& text);

struct BenchOptions {
  std::vector<std::string> maps;                               ///< Mesh files, in sweep order.
  std::vector<int> particles{100, 1000, 10000};                ///< Fixed particle counts N.
  std::vector<ImageSize> sizes{{20, 15}, {40, 30}, {80, 60}};  ///< Likelihood image sizes.
  std::vector<int> threads{1, 2};                              ///< Thread limits (ThreadLimit).
  std::vector<Spread> spreads{Spread::kTracking, Spread::kGlobal};  ///< Cloud spreads.
  std::vector<ParticlePackets> particle_packets{
      CloudScorerParams{}
          .particle_packets};  ///< The
                               ///< scorer's modes (innermost sweep); the filter's default.
  int repeat = 10;             ///< Timed steps per configuration (after one warm-up step).
  int min_repeat = 3;          ///< Timed steps always run, whatever max_seconds says.
  double max_seconds = 0.0;    ///< Stop a configuration's repeats once its timed steps took this
                               ///< long (after min_repeat); 0 = always run `repeat` steps.
  std::uint64_t seed = 1;      ///< Fixes the true pose, the noise and every filter draw.
  int window = 5;              ///< Decimation window of the measured image (DecimationOptions).
  double camera_height = 1.4;  ///< True camera height above the floor (m).
  std::string poses;           ///< TUM trajectory (camera optical frame in the map): the steps'
                               ///< true poses are taken along it; empty = one sampled free-space
                               ///< pose per map.
  Vector6d sigma = default_sigma();  ///< Tracking and trajectory spread: x, y, z (m), roll,
                                     ///< pitch, yaw (rad), in the map frame.
  bool prototype = true;             ///< Also time the naive prototype on every step's cloud.

  /// σ 0.5 m in x and y, 0.05 m in z, 10° in yaw, none in roll and pitch.
  static Vector6d default_sigma();
};

/// One measured frame: where the camera was and what it saw.
struct MeasuredFrame {
  Pose3d T_map_cam = Pose3d::Identity();  ///< True camera (optical frame) pose.
  std::vector<std::uint16_t> depth_mm;    ///< Full-resolution depth, mm, 0 = no return.
  double valid_fraction = 0.0;            ///< Share of its pixels with a valid return.
};

/// One map prepared for benchmarking: the Embree scene, its free space, the true camera poses and
/// the full-resolution noisy depth images seen from them (the "measured" frames).
struct Scene {
  std::string path;  ///< As given on the command line.
  std::string name;  ///< File name without directory and extension.
  std::unique_ptr<Map> map;
  std::unique_ptr<FreeSpace> free_space;  ///< Null when the map has none (allowed with --poses).
  Intrinsics full;                        ///< Full-resolution camera (640×480 Kinect-class).
  std::vector<MeasuredFrame> frames;      ///< Step k is measured from frames[k mod size()].
  std::vector<Pose3d> trajectory;         ///< T_map_cam of every --poses pose; empty without it.
  double setup_s = 0.0;                   ///< Seconds spent loading and preparing the map.
};

/// Loads the mesh, builds the map and its free space, and renders the measured frames: without
/// --poses one from a free-space pose that sees mostly valid depth (deterministic in seed), with
/// it up to `frame_count` poses evenly spaced along the trajectory. Throws std::runtime_error
/// naming the file.
Scene prepare_scene(const std::string& path, const BenchOptions& options, int frame_count);

/// Median milliseconds of one stage (and its extremes) over the timed repeats.
struct StageStats {
  double median = 0.0;
  double min = 0.0;
  double max = 0.0;
};

/// Stages in chart/table order; `total` is the median of the per-repeat sums of all five stages
/// (not the sum of the stage medians), so median-of-stage ≤ total ≤ Σ stage maxima.
struct StageTimes {
  StageStats predict, raycast, score, resample, estimate, total;
};

struct ConfigResult {
  std::string map;       ///< Path as given.
  std::string map_name;  ///< Short name for labels.
  std::size_t triangles = 0;
  int particles = 0;
  ImageSize size;
  int threads = 0;
  Spread spread = Spread::kTracking;
  ParticlePackets particle_packets = ParticlePackets::kAuto;  ///< The scorer's setting.
  bool particle_packets_used = false;  ///< Whether the timed steps traced across particles.
  double spread_ratio = 0.0;           ///< CloudScorer::spread_ratio() of the last step (NaN:
                                       ///< not measured, i.e. not kAuto).
  int repeats = 0;                     ///< Timed steps actually run.
  int resampled = 0;     ///< Timed steps in which the filter resampled (should be all).
  int valid_pixels = 0;  ///< Valid pixels of the decimated measured image.
  StageTimes ms;
  double wall_ms = 0.0;      ///< Median wall time of predict() + update() measured outside.
  double cores_used = 0.0;   ///< Process CPU time / wall time over the timed steps: below the
                             ///< thread count when other processes took the cores.
  double cpu_ms = 0.0;       ///< Median process CPU time of a step (all threads): on a shared
                             ///< machine the steadier figure for comparing 1-thread runs.
  double mrays_per_s = 0.0;  ///< particles·W·H / median raycast time.
  long long particles_at_10hz = 0;  ///< floor(100 ms / (total / particles)).
  double max_rss_mb = 0.0;          ///< Peak resident memory of the process so far (getrusage).
  double load1 = 0.0;               ///< 1-minute load average when the configuration started.
  double update_cpu_ms = 0.0;       ///< Median process CPU time of update() (ray casting, scoring,
                                    ///< estimate, resampling).
  long long particles_at_10hz_cpu = 0;  ///< floor(100 ms · threads / (cpu_ms / particles)): the
                                        ///< count if every thread had a core to itself.
  double hit_fraction = 0.0;            ///< Share of the prototype's rays that hit within range.
  std::string ray_cast_mode;            ///< How the filter's ray caster traces (packets, single).
  double coherence = 0.0;               ///< RayCaster::coherence() it decided by (NaN: not
                                        ///< measured).
  /// The naive prototype cast on the same clouds (cast only, no scoring), when run.
  struct Prototype {
    bool run = false;
    double packets_ms = 0.0, single_ms = 0.0;          ///< Median wall time per step.
    double packets_cpu_ms = 0.0, single_cpu_ms = 0.0;  ///< Median process CPU time per step.
    double packets_mrays_per_s = 0.0, single_mrays_per_s = 0.0;
    double best_mrays_per_s = 0.0;  ///< The faster of the two modes (wall).
    double speedup = 0.0;           ///< mrays_per_s (cast + score) / best_mrays_per_s (cast only).
    double speedup_cpu = 0.0;  ///< The same from CPU times: best prototype CPU time per ray over
                               ///< update() CPU time per ray (update also estimates and
                               ///< resamples, so this is the conservative one).
  } prototype;
};

/// Times one configuration: ThreadLimit(threads); filter with a fixed count (KLD off) that
/// resamples every step; per repeat re-initialise, predict a 0.1 m forward VO delta, update.
ConfigResult run_config(const Scene& scene, int particles, ImageSize size, int threads,
                        Spread spread, const BenchOptions& options,
                        ParticlePackets particle_packets = ParticlePackets::kAuto);

/// Output formats.
std::string json_line(const ConfigResult& r);
std::string table_header();
std::string table_row(const ConfigResult& r);
std::string markdown_header();
std::string markdown_row(const ConfigResult& r);

/// Stacked-bar chart, one bar per configuration (stages stacked), width × height PNG.
/// y_max_ms ≤ 0: fit the tallest bar. Throws std::runtime_error naming the path on failure.
void write_chart(const std::vector<ConfigResult>& results, const std::string& path, int width,
                 int height, double y_max_ms);

/// Peak resident set size of this process in MiB.
double max_rss_mb();
/// User + system CPU seconds of this process so far.
double process_cpu_seconds();
/// 1-minute load average, or -1 when unavailable.
double load_average_1min();

}  // namespace raymcl::bench
