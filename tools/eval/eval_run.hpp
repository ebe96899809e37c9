#pragma once
/// \file eval_run.hpp
/// One Monte Carlo run: the whole pipeline (service::replay_log, exactly as raymcl-replay drives
/// it) over an LCM log, scored against ground truth.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "raymcl/service/localizer_config.hpp"
#include "raymcl/service/trajectory_metrics.hpp"

namespace raymcl::eval {

/// Which run: a particle count and a seed.
struct RunSpec {
  int particles = 0;       ///< Fixed count (initial count with --adaptive).
  std::uint64_t seed = 0;  ///< filter.seed of this run.
};

/// Everything a run reports; trivially copyable so a child process can send it through a pipe.
struct RunResult {
  RunSpec spec;
  service::RunMetrics metrics;
  std::int64_t frames = 0;  ///< Depth frames processed.
  double wall_ms_per_frame =
      0.0;                       ///< Wall-clock time of the whole replay (decoding included)
                                 ///< per processed frame; metrics.ms_per_frame is the filter step.
  double final_particles = 0.0;  ///< Particle count after the last frame.
};

/// The config of one run: `base` with the run's seed and count. Not adaptive: initial and
/// global particle counts are both the run's count and KLD adaptation is off, so the count is
/// what is being measured. Adaptive: only the initial count is set.
service::LocalizerConfig run_config(const service::LocalizerConfig& base, const RunSpec& spec,
                                    bool adaptive);

/// Replays the log through the pipeline and scores the estimates. `on_frame(frames)` is called
/// after every processed frame. Throws std::runtime_error for an unreadable map or log, and
/// when not one frame was processed (the message says why: "<log>: 0 frames processed: ...").
RunResult run_once(const service::LocalizerConfig& config, const RunSpec& spec,
                   const std::string& log_path, const std::vector<service::StampedPose>& truth,
                   const service::MetricsOptions& metrics,
                   const std::function<void(std::int64_t)>& on_frame = {});

}  // namespace raymcl::eval
