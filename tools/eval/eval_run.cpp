#include "eval_run.hpp"

#include <chrono>
#include <stdexcept>

#include "raymcl/service/log_replay.hpp"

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
  std::vector<service::StampedEstimate> estimates;
  service::LogReplayHandlers handlers;
  handlers.on_output = [&](const service::LocalizerOutput& out, std::int64_t /*event_utime*/) {
    estimates.push_back({out.utime, out.T_map_cam, out.camera_covariance, out.timings.total_ms()});
    if (on_frame) on_frame(static_cast<std::int64_t>(estimates.size()));
    return service::ReplayControl::kContinue;
  };
  const auto start = std::chrono::steady_clock::now();
  service::replay_log(log_path, localizer, handlers);
  const double wall_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  // A run whose every frame was refused is a failed run, with the reason.
  if (const auto why = service::nothing_processed(localizer.stats()))
    throw std::runtime_error(log_path + ": " + *why);

  RunResult result;
  result.spec = spec;
  result.metrics = service::evaluate_run(estimates, truth, metrics);
  result.frames = static_cast<std::int64_t>(estimates.size());
  result.wall_ms_per_frame =
      estimates.empty() ? 0.0 : wall_ms / static_cast<double>(estimates.size());
  result.final_particles = static_cast<double>(localizer.filter().particles().size());
  return result;
}

}  // namespace raymcl::eval
