#pragma once
/// \file suite_options.hpp
/// raymcl-scenarios' command line.
#include <optional>
#include <string>
#include <vector>

#include "scenario_catalog.hpp"
#include "scenario_metrics.hpp"
#include "usage_error.hpp"

namespace raymcl::scenarios {

using tools::UsageError;

struct SuiteOptions {
  std::string map;         ///< --map: the mesh the localizer is given (required).
  std::string world;       ///< --world: the mesh raymcl-sim renders (default: --map).
  std::string config;      ///< --config: localizer config (default: raymcl.yaml beside the map when
                           ///< there is one; "none": the built-in defaults).
  std::string only;        ///< --only: scenario names or group letters, comma-separated ("" = all).
  CatalogOptions catalog;  ///< --rate, --quick, --kidnap-seeds, --global-seeds, --intrinsics,
                           ///< --boxes (default: <world>_boxes.yaml beside the world).
  MetricsSettings metrics;  ///< --converged-error.
  std::string cache_dir;    ///< --cache: recordings (default: <build>/scenarios/cache).
  std::string out_dir;      ///< --out: replay outputs (default: <build>/scenarios/runs/<map>).
  std::string json_path;    ///< --json: the results as JSON ("" = none).
  int jobs = 1;             ///< --jobs: programs at a time (1: each uses every core; N > 1: N
                            ///< programs of one thread each).
  std::vector<std::string> replay_args;  ///< --replay-arg (repeatable): extra raymcl-replay flags.
  bool list = false;                     ///< --list: print the scenarios and stop.
  bool generate_only = false;            ///< --generate-only: make the recordings, replay nothing.
  bool quiet = false;                    ///< --quiet: no progress lines on stderr.
};

/// Parses argv; nothing when --help was printed into `help_out`. Throws UsageError.
std::optional<SuiteOptions> parse_suite_options(int argc, const char* const* argv,
                                                std::string& help_out);

}  // namespace raymcl::scenarios
