#include "eval_run.hpp"

#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <stdexcept>

#include "raymcl/service/frame_scheduler.hpp"

namespace raymcl::eval {

service::LocalizerConfig run_config(const service::LocalizerConfig& base, const RunSpec& spec,
                                    bool adaptive) {
  service::LocalizerConfig config = base;
  config.filter.seed = spec.seed;
  config.filter.initial_particles = spec.particles;
  if (!adaptive) {
    config.filter.resampling.adaptive = false;
    config.filter.global_particles = spec.particles;
  }
  return config;
}

RunResult run_once(const service::LocalizerConfig& config, const RunSpec& spec,
                   const std::string& log_path, const std::vector<service::StampedPose>& truth,
                   const service::MetricsOptions& metrics,
                   const std::function<void(std::int64_t)>& on_frame) {
  service::Localizer localizer(config);
  lcm::LogFile log(log_path, "r");
  if (!log.good()) throw std::runtime_error(log_path + ": cannot open LCM log");

  std::vector<service::StampedEstimate> estimates;
  service::FrameScheduler scheduler(
      localizer, [&](const service::LocalizerOutput& out, std::int64_t /*event_utime*/) {
        estimates.push_back({out.utime, out.T_map_cam, out.camera_covariance,
                             out.timings.total_ms()});
        if (on_frame) on_frame(static_cast<std::int64_t>(estimates.size()));
      });
  const auto start = std::chrono::steady_clock::now();
  while (const lcm::LogEvent* event = log.readNextEvent())
    scheduler.on_message(event->channel, event->data, static_cast<std::size_t>(event->datalen),
                         event->timestamp);
  scheduler.finish();
  const double wall_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

  RunResult result;
  result.spec = spec;
  result.metrics = service::evaluate_run(estimates, truth, metrics);
  result.frames = static_cast<std::int64_t>(estimates.size());
  result.wall_ms_per_frame = estimates.empty() ? 0.0 : wall_ms / static_cast<double>(estimates.size());
  result.final_particles = static_cast<double>(localizer.filter().particles().size());
  return result;
}

}  // namespace raymcl::eval
