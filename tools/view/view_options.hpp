#pragma once
/// \file view_options.hpp
/// raymcl-view's command line: `raymcl-view depth ...` or `raymcl-view map ...`.
#include <cmath>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

#include "depth_view.hpp"
#include "raymcl/service/localizer_config.hpp"
#include "usage_error.hpp"

namespace raymcl::view {

using tools::UsageError;

enum class ViewMode { kDepth, kMap };

struct ViewOptions {
  ViewMode mode = ViewMode::kDepth;
  std::string out_path;             ///< --out: the PNG.
  int size = 1000;                  ///< --size: larger image dimension (pixels).
  std::int64_t frame = -1;          ///< --frame: 0-based processed frame (-1 = the last).
  service::LocalizerConfig config;  ///< depth: --config and every localizer flag; map: --config,
                                    ///< --map (mesh, free space and channel names).

  // depth
  std::string log_path;                           ///< --log: input LCM log.
  SimulatedPose pose = SimulatedPose::kEstimate;  ///< --pose estimate|best.
  int threads = 0;                                ///< --threads (0 = all cores).

  // map
  std::string estimate_tum;   ///< --tum: estimated trajectory (e.g. raymcl-replay --tum-out).
  std::string truth_tum;      ///< --gt: ground truth (e.g. raymcl-sim --gt-tum).
  std::string particles_log;  ///< --particles-log: raymcl-replay --out-log with RAYMCL_PARTICLES.
  double height = NAN;        ///< --height: slice z (m); NaN = camera height of the trajectories.
  bool free_space = true;     ///< false with --no-free-space.
};

/// Parses argv. Returns nothing when help was printed to `help_out`. Throws UsageError for a bad
/// command line, std::runtime_error for an unreadable config file.
std::optional<ViewOptions> parse_view_options(int argc, const char* const* argv,
                                              std::string& help_out);

}  // namespace raymcl::view
