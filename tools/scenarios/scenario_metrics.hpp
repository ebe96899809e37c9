#pragma once
/// \file scenario_metrics.hpp
/// What one replay of a scenario achieved, from the files it wrote: raymcl-replay's --tum-out
/// (camera optical poses) against the recording's ground truth for the errors, and its --out-log
/// RAYMCL_ESTIMATE messages (raymcl.estimate_t) for the covariance, the status and the particle
/// count of every frame.
#include <cstdint>
#include <string>
#include <vector>

#include "raymcl/pose.hpp"

namespace raymcl::scenarios {

struct MetricsSettings {
  double converged_error_m = 0.3;  ///< --converged-error: "found" = the camera position error
                                   ///< stays below this from then on (m; 0.3, as the fault tests).
};

struct ScenarioMetrics {
  int frames = 0;                  ///< Estimates (processed frames).
  double median_error_m = NAN;     ///< Median camera position error over all frames (m).
  double p95_error_m = NAN;        ///< 95th percentile of it (m).
  double within_3sigma = NAN;      ///< Share of estimates whose published position covariance holds
                                   ///< the true position at 3σ (trajectory_metrics.hpp).
  double tracking_share = NAN;     ///< Share of estimates with status TRACKING.
  double particles_median = NAN;   ///< Median particle count after each step.
  double converge_s = NAN;         ///< From the first frame to when the error stays below the
                                   ///< threshold until the first kidnap or the end (inf = never).
  std::vector<double> recover_s;   ///< The same from each kidnap to the next or the end.
  bool body_estimates = false;     ///< RAYMCL_ESTIMATE carried body poses (else camera poses).
  int searches = 0;                ///< Relocalization searches started (RAYMCL_ESTIMATE.searches
                                   ///< rising; the verification searches after a global start or
                                   ///< a switch included, docs/filter.md §7).
  int searches_while_tracked = 0;  ///< Of them, those started on a frame whose error was below
                                   ///< the threshold: on a run that is never kidnapped and was
                                   ///< started from its pose, every one is a false alarm.
  int switches = 0;                ///< Frames whose step replaced the cloud (relocalized = 1).
  double tracked_minutes = 0.0;    ///< Log time (min) of the frames whose error was below the
                                   ///< threshold: the false-alarm rate is per this.
};

/// Kidnap times (utime of the first frame after each jump) from raymcl-sim's --info-json.
std::vector<std::int64_t> read_kidnap_utimes(const std::string& info_json);

/// Time (s after `from`) after which every error of [from, until) stays below threshold; inf when
/// the last one does not, 0 when all do. `errors` are (utime, error) in time order.
double settle_time(const std::vector<std::pair<std::int64_t, double>>& errors, std::int64_t from,
                   std::int64_t until, double threshold);

/// Reads the files of one replay. T_body_cam is the recording's mount (to compare body estimates
/// with the true body). Throws std::runtime_error naming a file it cannot read.
ScenarioMetrics evaluate_replay(const std::string& estimate_tum, const std::string& out_log,
                                const std::string& truth_tum, const Pose3d& T_body_cam,
                                const std::vector<std::int64_t>& kidnap_utimes,
                                const MetricsSettings& settings);

}  // namespace raymcl::scenarios
