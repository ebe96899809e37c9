#pragma once
/// \file eval_options.hpp
/// raymcl-eval's command line: the Monte Carlo design (particle counts × runs), outputs, and
/// every localizer flag of README.md "Programs" except --particles, which here is the list of
/// counts.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "raymcl/service/localizer_config.hpp"
#include "raymcl/service/trajectory_metrics.hpp"
#include "usage_error.hpp"

namespace raymcl::eval {

using tools::UsageError;

struct EvalOptions {
  std::string log_path;  ///< --log: LCM log with depth frames and VO.
  std::string gt_path;   ///< --gt: ground-truth camera poses (TUM).
  std::vector<int> particle_counts{
      12, 25, 50, 100, 200, 400, 1000};  ///< --particles: counts
                                         ///< evaluated (Fallon et al.'s fig. 1.5 used 12 … 400).
  int runs = 20;                    ///< --runs: seeds per count (Fallon et al. §1.4: 20 runs).
  int jobs = 0;                     ///< --jobs: runs in parallel (0 = one per core).
  bool adaptive = false;            ///< --adaptive: keep KLD adaptation on (then a count is
                                    ///< only the initial size). Off by default so each run
                                    ///< really uses its count: a fair comparison.
  std::string json_path;            ///< --json: per-run results.
  std::string plot_dir;             ///< --plot-dir: accuracy.png and timing.png.
  int plot_width = 1000;            ///< --plot-size W,H: size of each PNG (pixels).
  int plot_height = 600;            ///< (height of each PNG).
  bool quiet = false;               ///< --quiet: no progress bar, no notes.
  service::MetricsOptions metrics;  ///< --lost-error, --lost-time.
  service::LocalizerConfig config;  ///< --config and the localizer flags; the base seed is
                                    ///< config.filter.seed (run r uses seed + r).
  bool init_from_gt = false;        ///< No --init-* given: start at the first ground-truth pose.
};

/// Parses argv. Returns nothing when --help was printed (to `help_out`). Throws UsageError for
/// a bad command line, std::runtime_error for an unreadable config file.
std::optional<EvalOptions> parse_eval_options(int argc, const char* const* argv,
                                              std::string& help_out);

}  // namespace raymcl::eval
