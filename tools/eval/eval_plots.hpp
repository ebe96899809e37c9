#pragma once
/// \file eval_plots.hpp
/// Fallon et al.'s evaluation figures (docs/references.md) as PNGs: accuracy.png (fig. 1.5: median
/// error and share of estimates within 3σ against the particle count, log x) and timing.png
/// (fig. 1.6: filter milliseconds per frame against the particle count). Every run is a faint dot;
/// the line is the per-count summary of the table.
#include <string>
#include <vector>

#include "eval_report.hpp"

namespace raymcl::eval {

struct PlotOptions {
  int width = 1000;             ///< Pixels of each PNG.
  int height = 600;             ///< Pixels of each PNG.
  double frame_rate_hz = 10.0;  ///< Real-time budget line on timing.png (seed: 10 Hz data).
  std::string subtitle;         ///< Appended to the titles (e.g. the log name).
};

/// Writes <dir>/accuracy.png and <dir>/timing.png (creating dir); returns their paths.
/// Throws std::runtime_error naming the file when one cannot be written.
std::vector<std::string> write_eval_plots(const std::string& dir,
                                          const std::vector<RunRecord>& runs,
                                          const std::vector<CountSummary>& rows,
                                          const PlotOptions& options);

}  // namespace raymcl::eval
