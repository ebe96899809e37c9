#include "bench.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "raymcl/depth_renderer.hpp"
#include "raymcl/kinect_noise.hpp"
#include "raymcl/mesh_io.hpp"
#include "raymcl/parallel.hpp"
#include "raymcl/particle_filter.hpp"
#include "raymcl/random.hpp"

namespace raymcl::bench {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Median of a non-empty sample (mean of the two middle values for an even count).
double median(std::vector<double> v) {
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  const double upper = v[mid];
  if (v.size() % 2 == 1) return upper;
  const double lower = *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid));
  return 0.5 * (lower + upper);
}

StageStats stats(const std::vector<double>& v) {
  return {median(v), *std::min_element(v.begin(), v.end()), *std::max_element(v.begin(), v.end())};
}

// Candidate true poses tried before settling for the one that sees the most valid depth.
constexpr int kPoseCandidates = 32;
// A candidate seeing at least this share of valid pixels is taken at once.
constexpr double kGoodValidFraction = 0.8;

}  // namespace

const char* to_string(Spread spread) {
  return spread == Spread::kTracking ? "tracking" : "global";
}

Spread parse_spread(const std::string& text) {
  if (text == "tracking") return Spread::kTracking;
  if (text == "global") return Spread::kGlobal;
  throw std::invalid_argument("--spread: '" + text + "' is neither tracking nor global");
}

ImageSize parse_image_size(const std::string& text) {
  const auto x = text.find_first_of("xX");
  ImageSize size;
  try {
    if (x == std::string::npos) throw std::invalid_argument("no x");
    std::size_t used_w = 0, used_h = 0;
    const std::string w = text.substr(0, x), h = text.substr(x + 1);
    size.width = std::stoi(w, &used_w);
    size.height = std::stoi(h, &used_h);
    if (used_w != w.size() || used_h != h.size()) throw std::invalid_argument("trailing");
  } catch (const std::exception&) {
    throw std::invalid_argument("--size: '" + text + "' is not WxH (e.g. 20x15)");
  }
  if (size.width < 1 || size.height < 1)
    throw std::invalid_argument("--size: '" + text + "' must be positive");
  return size;
}

Scene prepare_scene(const std::string& path, const BenchOptions& options) {
  const auto start = Clock::now();
  Scene scene;
  scene.path = path;
  scene.name = std::filesystem::path(path).stem().string();
  scene.map = std::make_unique<Map>(load_mesh(path));
  scene.free_space = std::make_unique<FreeSpace>(*scene.map);
  if (scene.free_space->empty())
    throw std::runtime_error(path + ": no free space for a camera (SPEC §3 free-space rules)");

  // The measured frame: the exact full-resolution view from a free-space pose, with the
  // structured-light noise model, later decimated per image size as the filter would see it.
  DepthRendererOptions render_options;
  render_options.normals = false;
  render_options.colors = false;
  const DepthRenderer renderer(*scene.map, scene.full, render_options);
  KinectNoiseParams noise_params;
  noise_params.seed = options.seed;
  const KinectNoise noise(noise_params);
  const FilterConfig defaults;
  const double d_min = defaults.likelihood.d_min, d_max = defaults.likelihood.d_max;

  RandomStream rng(options.seed, 0, 0, StreamPurpose::kTest);
  RenderedImage image;
  std::vector<std::uint16_t> depth_mm(static_cast<std::size_t>(scene.full.width) * scene.full.height);
  double best = -1.0;
  for (int candidate = 0; candidate < kPoseCandidates && best < kGoodValidFraction; ++candidate) {
    const FreeCell cell = scene.free_space->sample(rng);
    const double yaw = rng.uniform(-M_PI, M_PI);
    Pose3d pose = Pose3d::Identity();
    pose.linear() = rpy_to_rotation(0.0, 0.0, yaw) * R_body_optical();
    pose.translation() = Eigen::Vector3d(cell.x, cell.y, cell.floor_z + options.camera_height);
    renderer.render(pose, image);
    noise.apply(image.depth_m.data(), image.incidence_cos.data(), image.width, image.height, 0,
                depth_mm.data());
    std::size_t valid = 0;
    for (std::uint16_t mm : depth_mm)
      if (mm > 0 && mm * 1e-3 >= d_min && mm * 1e-3 <= d_max) ++valid;
    const double fraction = static_cast<double>(valid) / static_cast<double>(depth_mm.size());
    if (fraction > best) {
      best = fraction;
      scene.true_pose = pose;
      scene.depth_mm = depth_mm;
    }
  }
  scene.valid_fraction = best;
  scene.setup_s = seconds_since(start);
  return scene;
}

ConfigResult run_config(const Scene& scene, int particles, ImageSize size, int threads,
                        Spread spread, const BenchOptions& options) {
  ConfigResult r;
  r.map = scene.path;
  r.map_name = scene.name;
  r.triangles = scene.map->triangle_count();
  r.particles = particles;
  r.size = size;
  r.threads = threads;
  r.spread = spread;
  r.load1 = load_average_1min();

  const ThreadLimit limit(threads);
  const DecimatedCamera camera(scene.full, DecimationOptions{size.width, size.height, options.window});
  FilterConfig config;
  config.seed = options.seed;
  config.initial_particles = particles;
  config.global_particles = particles;
  config.adaptive = false;           // N stays fixed, so every repeat costs the same.
  config.resample_ess_ratio = 1.0;   // ESS < N always: the resample stage runs every step.
  // The step on a global cloud, not the one-time first-frame search after init_global (which
  // costs up to `rounds` more ray-cast stages; README "Tuning").
  config.global_search.rounds = 0;
  std::vector<float> measured;
  camera.decimate(scene.depth_mm.data(), config.likelihood.d_min, config.likelihood.d_max, measured);
  for (float d : measured)
    if (d >= config.likelihood.d_min && d <= config.likelihood.d_max) ++r.valid_pixels;  // NaN fails.

  ParticleFilter filter(*scene.map, scene.free_space.get(), camera, config);
  const double deg = M_PI / 180.0;
  Vector6d sigma;
  sigma << 0.5, 0.5, 0.05, 0.0, 0.0, 10.0 * deg;
  Odometry odometry;
  odometry.T_prev_curr.translation() = Eigen::Vector3d(0.0, 0.0, 0.1);  // 0.1 m along optical +Z.
  const double dt = 0.1;                                                 // 10 Hz frames.

  // Re-initialised before every step so that a global cloud stays global (one update would
  // otherwise collapse it onto the few particles that fit).
  const auto initialise = [&] {
    if (spread == Spread::kTracking)
      filter.init_gaussian(scene.true_pose, sigma, particles);
    else
      filter.init_global(config.global_height_min, config.global_height_max, particles);
  };
  const auto step = [&] {
    filter.predict(odometry, dt);
    return filter.update(measured).resampled;
  };

  initialise();
  step();  // Warm-up: first-touch allocations, TBB workers, caches.

  std::vector<double> predict, raycast, score, resample, estimate, total, wall, cpu;
  const int repeats = std::max(options.repeat, 1);
  double timed_s = 0.0, cpu_s = 0.0;
  for (int i = 0; i < repeats; ++i) {
    if (options.max_seconds > 0.0 && i >= options.min_repeat && timed_s >= options.max_seconds) break;
    initialise();
    const double cpu_start = process_cpu_seconds();
    const auto start = Clock::now();
    if (step()) ++r.resampled;
    const double s = seconds_since(start);
    const double step_cpu_s = process_cpu_seconds() - cpu_start;
    cpu_s += step_cpu_s;
    cpu.push_back(step_cpu_s * 1e3);
    timed_s += s;
    const StepTimings& t = filter.timings();
    predict.push_back(t.predict_ms);
    raycast.push_back(t.raycast_ms);
    score.push_back(t.score_ms);
    resample.push_back(t.resample_ms);
    estimate.push_back(t.estimate_ms);
    total.push_back(t.total_ms());
    wall.push_back(s * 1e3);
  }
  r.repeats = static_cast<int>(total.size());
  r.ms = StageTimes{stats(predict), stats(raycast), stats(score),
                    stats(resample), stats(estimate), stats(total)};
  r.wall_ms = median(wall);
  r.cores_used = timed_s > 0.0 ? cpu_s / timed_s : 0.0;
  r.cpu_ms = median(cpu);
  const double rays = static_cast<double>(particles) * size.width * size.height;
  r.mrays_per_s = r.ms.raycast.median > 0.0 ? rays / (r.ms.raycast.median * 1e3) : 0.0;
  const double ms_per_particle = r.ms.total.median / particles;
  r.particles_at_10hz = ms_per_particle > 0.0
                            ? static_cast<long long>(std::floor(100.0 / ms_per_particle))
                            : 0;
  r.max_rss_mb = max_rss_mb();
  return r;
}

double max_rss_mb() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0.0;
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // Linux reports KiB.
}

double process_cpu_seconds() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0.0;
  const auto seconds = [](const timeval& t) { return t.tv_sec + 1e-6 * t.tv_usec; };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

double load_average_1min() {
  double load[1];
  return getloadavg(load, 1) == 1 ? load[0] : -1.0;
}

}  // namespace raymcl::bench
