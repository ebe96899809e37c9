#pragma once
/// \file scenario_report.hpp
/// The suite's results: one markdown table on stdout and the same as JSON.
#include <ostream>
#include <string>
#include <vector>

#include "recording_cache.hpp"
#include "scenario_catalog.hpp"
#include "scenario_metrics.hpp"

namespace raymcl::scenarios {

/// One scenario, generated (or reused) and replayed.
struct ScenarioRun {
  ScenarioSpec spec;
  Recording recording;
  std::string map;         ///< The map the localizer was given.
  std::string replay_dir;  ///< Where the replay's outputs are.
  ScenarioMetrics metrics;
  double replay_fps = NAN;      ///< raymcl-replay's own frames/s (map loading excluded).
  double replay_seconds = 0.0;  ///< Wall-clock time of the whole replay process.
  std::string error;            ///< Generation or replay failure ("" = none).
};

/// Searches started while the camera was tracked, summed over the runs that are never kidnapped
/// and start from their pose: each is a false alarm of the kidnap detector (docs/filter.md §7).
struct FalseAlarms {
  int runs = 0;                  ///< Runs counted.
  int searches = 0;              ///< Searches started on a frame tracked within the threshold.
  double tracked_minutes = 0.0;  ///< Their tracked log time (min).
  double per_hour() const {
    return tracked_minutes > 0.0 ? 60.0 * searches / tracked_minutes : 0.0;
  }
};
FalseAlarms false_alarms(const std::vector<ScenarioRun>& runs);

/// The markdown table (columns in tools/scenarios/README.md), then the false-alarm line.
void write_table(std::ostream& out, const std::vector<ScenarioRun>& runs);

/// A JSON object: {"map", "config", "runs": [...]} with every field of every run.
void write_json(std::ostream& out, const std::string& map, const std::string& config,
                const std::vector<ScenarioRun>& runs);

}  // namespace raymcl::scenarios
