#include "bench.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numeric>
#include <stdexcept>

#include "naive_prototype.hpp"
#include "raymcl/depth_renderer.hpp"
#include "raymcl/kinect_noise.hpp"
#include "raymcl/mesh_io.hpp"
#include "raymcl/parallel.hpp"
#include "raymcl/particle_filter.hpp"
#include "raymcl/random.hpp"
#include "raymcl/service/tum_trajectory.hpp"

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

Vector6d BenchOptions::default_sigma() {
  Vector6d sigma;
  sigma << 0.5, 0.5, 0.05, 0.0, 0.0, 10.0 * M_PI / 180.0;
  return sigma;
}

const char* to_string(Spread spread) {
  switch (spread) {
    case Spread::kTracking:
      return "tracking";
    case Spread::kGlobal:
      return "global";
    case Spread::kTrajectory:
      return "trajectory";
  }
  return "?";
}

Spread parse_spread(const std::string& text) {
  if (text == "tracking") return Spread::kTracking;
  if (text == "global") return Spread::kGlobal;
  if (text == "trajectory") return Spread::kTrajectory;
  throw std::invalid_argument("--spread: '" + text + "' is not tracking, global or trajectory");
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

namespace {

/// Renders the noisy full-resolution frame seen from T_map_cam.
struct FrameRenderer {
  FrameRenderer(const Map& map, const Intrinsics& full, std::uint64_t seed)
      : renderer(map, full, render_options()), noise(noise_params(seed)) {}

  MeasuredFrame render(const Pose3d& T_map_cam, std::uint64_t frame) {
    MeasuredFrame out;
    out.T_map_cam = T_map_cam;
    renderer.render(T_map_cam, image);
    out.depth_mm.resize(image.depth_m.size());
    noise.apply(image.depth_m.data(), image.incidence_cos.data(), image.width, image.height, frame,
                out.depth_mm.data());
    const FilterConfig defaults;
    const double d_min = defaults.likelihood.d_min, d_max = defaults.likelihood.d_max;
    std::size_t valid = 0;
    for (std::uint16_t mm : out.depth_mm)
      if (mm > 0 && mm * 1e-3 >= d_min && mm * 1e-3 <= d_max) ++valid;
    out.valid_fraction = static_cast<double>(valid) / static_cast<double>(out.depth_mm.size());
    return out;
  }

  static DepthRendererOptions render_options() {
    DepthRendererOptions options;
    options.normals = false;
    options.colors = false;
    return options;
  }
  static KinectNoiseParams noise_params(std::uint64_t seed) {
    KinectNoiseParams params;
    params.seed = seed;
    return params;
  }

  DepthRenderer renderer;
  KinectNoise noise;
  RenderedImage image;
};

}  // namespace

Scene prepare_scene(const std::string& path, const BenchOptions& options, int frame_count) {
  const auto start = Clock::now();
  Scene scene;
  scene.path = path;
  scene.name = std::filesystem::path(path).stem().string();
  scene.map = std::make_unique<Map>(load_mesh(path));
  scene.free_space = std::make_unique<FreeSpace>(*scene.map);
  if (scene.free_space->empty()) {
    // A scan of one room may have no free space by the free-space rules; with --poses the
    // trajectory says where a camera can be, and only the global spread needs free space.
    if (options.poses.empty())
      throw std::runtime_error(path + ": no free space for a camera (give --poses TUM)");
    scene.free_space.reset();
  }

  // The measured frames: the exact full-resolution view with the structured-light noise model,
  // later decimated per image size as the filter would see it.
  FrameRenderer renderer(*scene.map, scene.full, options.seed);
  if (!options.poses.empty()) {
    for (const service::StampedPose& p : service::read_tum(options.poses))
      scene.trajectory.push_back(p.T_map_cam);
    const std::size_t count =
        std::min<std::size_t>(std::max(frame_count, 1), scene.trajectory.size());
    for (std::size_t k = 0; k < count; ++k) {
      // Evenly spaced along the trajectory, first and last pose included.
      const std::size_t index = count == 1 ? 0 : k * (scene.trajectory.size() - 1) / (count - 1);
      scene.frames.push_back(renderer.render(scene.trajectory[index], k));
    }
  } else {
    RandomStream rng(options.seed, 0, 0, StreamPurpose::kTest);
    MeasuredFrame best;
    best.valid_fraction = -1.0;
    for (int candidate = 0; candidate < kPoseCandidates && best.valid_fraction < kGoodValidFraction;
         ++candidate) {
      const FreeCell cell = scene.free_space->sample(rng);
      const double yaw = rng.uniform(-M_PI, M_PI);
      Pose3d pose = Pose3d::Identity();
      pose.linear() = rpy_to_rotation(0.0, 0.0, yaw) * R_body_optical();
      pose.translation() = Eigen::Vector3d(cell.x, cell.y, cell.floor_z + options.camera_height);
      MeasuredFrame frame = renderer.render(pose, 0);
      if (frame.valid_fraction > best.valid_fraction) best = std::move(frame);
    }
    scene.frames.push_back(std::move(best));
  }
  scene.setup_s = seconds_since(start);
  return scene;
}

ConfigResult run_config(const Scene& scene, int particles, ImageSize size, int threads,
                        Spread spread, const BenchOptions& options,
                        ParticlePackets particle_packets) {
  ConfigResult r;
  r.map = scene.path;
  r.map_name = scene.name;
  r.triangles = scene.map->triangle_count();
  r.particles = particles;
  r.size = size;
  r.threads = threads;
  r.spread = spread;
  r.particle_packets = particle_packets;
  r.load1 = load_average_1min();
  if (spread == Spread::kGlobal && !scene.free_space)
    throw std::runtime_error(scene.path + ": the global spread needs free space, the map has none");
  if (spread == Spread::kTrajectory && scene.trajectory.empty())
    throw std::runtime_error("the trajectory spread needs --poses");

  const ThreadLimit limit(threads);
  const CameraSensorParams camera_params{
      scene.full, DecimationOptions{size.width, size.height, options.window}, default_T_body_cam()};
  const DecimatedCamera camera(camera_params.intrinsics, camera_params.decimation);
  FilterConfig config;
  config.seed = options.seed;
  config.initial_particles = particles;
  config.global_particles = particles;
  config.resampling.adaptive = false;     // N stays fixed, so every repeat costs the same.
  config.resampling.ess_ratio = 1.0;      // ESS < N always: the resample stage runs every step.
  config.relocalization.enabled = false;  // Timings of the step itself, never of a search.
  // The step on a global cloud, not the one-time first-frame search after init_global (which
  // costs up to `rounds` more ray-cast stages; README "Tuning").
  config.global_search.rounds = 0;
  config.scoring.particle_packets = particle_packets;
  std::vector<std::vector<float>> measured(scene.frames.size());
  for (std::size_t f = 0; f < scene.frames.size(); ++f)
    camera.decimate(scene.frames[f].depth_mm.data(), config.likelihood.d_min,
                    config.likelihood.d_max, measured[f]);
  for (float d : measured.front())
    if (d >= config.likelihood.d_min && d <= config.likelihood.d_max)
      ++r.valid_pixels;  // NaN fails.

  ParticleFilter filter(*scene.map, scene.free_space.get(), {camera_params}, config);
  r.ray_cast_mode = to_string(filter.sensor(0).ray_caster().mode());
  r.coherence = filter.sensor(0).ray_caster().coherence();
  Odometry odometry;
  odometry.T_prev_curr.translation() = Eigen::Vector3d(0.1, 0.0, 0.0);  // 0.1 m along body +X.
  const double dt = 0.1;                                                // 10 Hz frames.
  const Pose3d T_cam_body = default_T_body_cam().inverse();
  std::vector<Pose3d> trajectory_bodies;
  for (const Pose3d& T_map_cam : scene.trajectory)
    trajectory_bodies.push_back(T_map_cam * T_cam_body);

  const NaivePrototype packets(*scene.map, camera.rays(),
                               static_cast<float>(config.likelihood.d_max),
                               PrototypeMode::kPackets);
  const NaivePrototype single(*scene.map, camera.rays(),
                              static_cast<float>(config.likelihood.d_max),
                              PrototypeMode::kSingleRays);
  std::vector<Pose3d> cameras;  // The cloud's camera poses as it is weighed.
  std::vector<float> depth;

  // Re-initialised before every step so that a global cloud stays global (one update would
  // otherwise collapse it onto the few particles that fit); step k is measured from frame k.
  std::size_t frame = 0;
  const auto initialise = [&](std::size_t k) {
    frame = k % scene.frames.size();
    const Pose3d T_map_body = scene.frames[frame].T_map_cam * T_cam_body;
    if (spread == Spread::kTracking)
      filter.init_gaussian(T_map_body, options.sigma, particles);
    else if (spread == Spread::kTrajectory)
      filter.init_gaussian(trajectory_bodies, options.sigma, particles);
    else
      filter.init_global(particles);
  };
  struct StepTimes {
    double wall_s = 0.0, cpu_s = 0.0, update_cpu_s = 0.0;
    bool resampled = false;
  };
  const auto step = [&] {
    StepTimes t;
    const double cpu0 = process_cpu_seconds();
    auto start = Clock::now();
    filter.predict(odometry, dt);
    t.wall_s = seconds_since(start);
    const double cpu1 = process_cpu_seconds();
    cameras.clear();
    for (const Particle& p : filter.particles())
      cameras.push_back(filter.sensor(0).T_map_cam(p.T_map_body));
    const double cpu2 = process_cpu_seconds();
    start = Clock::now();
    t.resampled = filter.update(measured[frame]).resampled;
    t.wall_s += seconds_since(start);
    t.update_cpu_s = process_cpu_seconds() - cpu2;
    t.cpu_s = (cpu1 - cpu0) + t.update_cpu_s;
    return t;
  };
  const auto time_prototype = [&](const NaivePrototype& proto, std::vector<double>& wall_ms,
                                  std::vector<double>& cpu_ms) {
    const double cpu0 = process_cpu_seconds();
    const auto start = Clock::now();
    proto.cast(cameras, depth);
    wall_ms.push_back(seconds_since(start) * 1e3);
    cpu_ms.push_back((process_cpu_seconds() - cpu0) * 1e3);
  };

  initialise(0);
  step();  // Warm-up: first-touch allocations, TBB workers, caches.

  std::vector<double> predict, raycast, score, resample, estimate, total, wall, cpu, update_cpu;
  std::vector<double> packets_ms, packets_cpu, single_ms, single_cpu;
  std::size_t hits = 0, rays = 0;
  const int repeats = std::max(options.repeat, 1);
  double timed_s = 0.0, cpu_s = 0.0;
  for (int i = 0; i < repeats; ++i) {
    if (options.max_seconds > 0.0 && i >= options.min_repeat && timed_s >= options.max_seconds)
      break;
    initialise(static_cast<std::size_t>(i));
    const StepTimes s = step();
    if (s.resampled) ++r.resampled;
    r.particle_packets_used = filter.scorer().used_particle_packets();
    r.spread_ratio = filter.scorer().spread_ratio();
    cpu_s += s.cpu_s;
    cpu.push_back(s.cpu_s * 1e3);
    update_cpu.push_back(s.update_cpu_s * 1e3);
    timed_s += s.wall_s;
    const StepTimings& t = filter.timings();
    predict.push_back(t.predict_ms);
    raycast.push_back(t.raycast_ms);
    score.push_back(t.score_ms);
    resample.push_back(t.resample_ms);
    estimate.push_back(t.estimate_ms);
    total.push_back(t.total_ms());
    wall.push_back(s.wall_s * 1e3);
    if (options.prototype) {
      // Interleaved with the steps, so that both see the same load; the same clouds.
      time_prototype(packets, packets_ms, packets_cpu);
      for (float d : depth) hits += std::isfinite(d);
      rays += depth.size();
      time_prototype(single, single_ms, single_cpu);
      timed_s += (packets_ms.back() + single_ms.back()) * 1e-3;
    }
  }
  r.repeats = static_cast<int>(total.size());
  r.ms = StageTimes{stats(predict),  stats(raycast),  stats(score),
                    stats(resample), stats(estimate), stats(total)};
  r.wall_ms = median(wall);
  r.cores_used = timed_s > 0.0 && !wall.empty()
                     ? cpu_s / (std::accumulate(wall.begin(), wall.end(), 0.0) * 1e-3)
                     : 0.0;
  r.cpu_ms = median(cpu);
  r.update_cpu_ms = median(update_cpu);
  const double step_rays = static_cast<double>(particles) * size.width * size.height;
  r.mrays_per_s = r.ms.raycast.median > 0.0 ? step_rays / (r.ms.raycast.median * 1e3) : 0.0;
  const double ms_per_particle = r.ms.total.median / particles;
  r.particles_at_10hz =
      ms_per_particle > 0.0 ? static_cast<long long>(std::floor(100.0 / ms_per_particle)) : 0;
  const double cpu_ms_per_particle = r.cpu_ms / particles;
  r.particles_at_10hz_cpu =
      cpu_ms_per_particle > 0.0
          ? static_cast<long long>(std::floor(100.0 * threads / cpu_ms_per_particle))
          : 0;
  if (options.prototype) {
    ConfigResult::Prototype& p = r.prototype;
    p.run = true;
    p.packets_ms = median(packets_ms);
    p.single_ms = median(single_ms);
    p.packets_cpu_ms = median(packets_cpu);
    p.single_cpu_ms = median(single_cpu);
    p.packets_mrays_per_s = p.packets_ms > 0.0 ? step_rays / (p.packets_ms * 1e3) : 0.0;
    p.single_mrays_per_s = p.single_ms > 0.0 ? step_rays / (p.single_ms * 1e3) : 0.0;
    p.best_mrays_per_s = std::max(p.packets_mrays_per_s, p.single_mrays_per_s);
    p.speedup = p.best_mrays_per_s > 0.0 ? r.mrays_per_s / p.best_mrays_per_s : 0.0;
    const double best_cpu = std::min(p.packets_cpu_ms, p.single_cpu_ms);
    p.speedup_cpu = r.update_cpu_ms > 0.0 ? best_cpu / r.update_cpu_ms : 0.0;
    r.hit_fraction = rays > 0 ? static_cast<double>(hits) / static_cast<double>(rays) : 0.0;
  }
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
