#pragma once
/// \file eval_report.hpp
/// Summaries of the Monte Carlo runs per particle count (Fallon et al.'s fig. 1.5 averages 20 runs)
/// and their text forms: a markdown table and per-run JSON.
#include <iosfwd>
#include <string>
#include <vector>

#include "eval_run.hpp"

namespace raymcl::eval {

/// The outcome of one run as the parent saw it: a result, or the reason there is none.
struct RunRecord {
  RunSpec spec;
  bool ok = false;    ///< The run finished and sent its result.
  RunResult result;   ///< Valid when ok.
  std::string error;  ///< Why not, when !ok.
};

/// One row of the table: all runs of one particle count.
struct CountSummary {
  int particles = 0;
  int runs = 0;                    ///< Runs that finished.
  int failed = 0;                  ///< Runs that did not (crashed, error).
  double median_error_m = 0.0;     ///< Median over runs of each run's median position error.
  double rms_error_m = 0.0;        ///< Median over runs of each run's RMS position error.
  double median_rot_deg = 0.0;     ///< Median over runs of each run's median rotation error.
  double within_3sigma = 0.0;      ///< Mean over runs of the share within 3σ (0–1).
  int lost = 0;                    ///< Runs that got lost (failed runs count as lost).
  double ms_per_frame = 0.0;       ///< Mean over runs of the filter step time (ms).
  double wall_ms_per_frame = 0.0;  ///< Mean over runs of the wall time per frame (ms).
};

/// One summary per distinct particle count, in increasing count.
std::vector<CountSummary> summarize(const std::vector<RunRecord>& runs);

/// Markdown table: particles | runs | median error | RMS | median rot | within 3σ | lost |
/// ms/frame.
void write_markdown_table(std::ostream& out, const std::vector<CountSummary>& rows);

/// A JSON array with one object per run: particles, seed, median_error_m, rms_error_m,
/// median_rot_deg, within_3sigma (0–1), lost, ms_per_frame, and frames, matched, longest_off_s,
/// wall_ms_per_frame, ok, error. Non-finite numbers are written as null.
void write_runs_json(std::ostream& out, const std::vector<RunRecord>& runs);

}  // namespace raymcl::eval
