#include "eval_plots.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <stdexcept>

#include "line_chart.hpp"
#include "png_file.hpp"

namespace raymcl::eval {

using chart::ChartAxes;
using chart::ChartReference;
using chart::ChartSeries;
using chart::draw_line_chart;
using chart::nice_ticks;

namespace {

const cv::Scalar kBlue(180, 110, 30), kLightBlue(230, 200, 160);
const cv::Scalar kOrange(20, 130, 240);
const cv::Scalar kGreen(60, 150, 40), kLightGreen(180, 220, 170);
const cv::Scalar kGrey(130, 130, 130), kRed(40, 40, 200);

/// Per-run points, spread a little around their count so that equal values stay visible.
struct RunPoints {
  std::vector<double> x, median, within, ms;
};

RunPoints run_points(const std::vector<RunRecord>& runs, bool log_x) {
  std::map<int, int> seen, total;
  for (const RunRecord& r : runs) ++total[r.spec.particles];
  RunPoints p;
  for (const RunRecord& r : runs) {
    if (!r.ok) continue;
    const int n = total[r.spec.particles], k = seen[r.spec.particles]++;
    const double spread = n > 1 ? (static_cast<double>(k) / (n - 1) - 0.5) : 0.0;
    const double x = log_x ? r.spec.particles * std::pow(10.0, 0.04 * spread)
                           : r.spec.particles * (1.0 + 0.04 * spread);
    p.x.push_back(x);
    p.median.push_back(r.result.metrics.median_error_m);
    p.within.push_back(100.0 * r.result.metrics.within_3sigma);
    p.ms.push_back(r.result.metrics.ms_per_frame);
  }
  return p;
}

ChartSeries dots(std::vector<double> x, std::vector<double> y, const cv::Scalar& color,
                 const std::string& label) {
  ChartSeries s;
  s.label = label;
  s.color = color;
  s.x = std::move(x);
  s.y = std::move(y);
  s.line = false;
  s.marker_radius = 3;
  s.filled = false;
  return s;
}

ChartSeries line(const std::vector<CountSummary>& rows, double CountSummary::*field, double factor,
                 const cv::Scalar& color, const std::string& label) {
  ChartSeries s;
  s.label = label;
  s.color = color;
  for (const CountSummary& r : rows) {
    s.x.push_back(r.particles);
    s.y.push_back(r.*field * factor);
  }
  return s;
}

}  // namespace

std::vector<std::string> write_eval_plots(const std::string& dir,
                                          const std::vector<RunRecord>& runs,
                                          const std::vector<CountSummary>& rows,
                                          const PlotOptions& options) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (!std::filesystem::is_directory(dir))
    throw std::runtime_error(dir + ": cannot create plot directory");

  std::vector<double> counts;
  for (const CountSummary& r : rows) counts.push_back(r.particles);
  const std::string suffix = options.subtitle.empty() ? "" : " - " + options.subtitle;
  std::vector<std::string> written;

  // Fig. 1.5: accuracy against the particle count.
  {
    cv::Mat image(options.height, options.width, CV_8UC3, cv::Scalar(255, 255, 255));
    const int half = options.width / 2;
    const RunPoints p = run_points(runs, true);

    ChartAxes error_axes;
    error_axes.title = "Position error" + suffix;
    error_axes.x_label = "particles";
    error_axes.y_label = "error (m)";
    error_axes.log_x = true;
    error_axes.x_ticks = counts;
    // Lost runs can be metres off (seed: > 3.5 m); keep the scale on the summaries and pin the
    // outliers to the top edge.
    double top = 0.05;
    for (const CountSummary& r : rows)
      for (const double v : {r.median_error_m, r.rms_error_m})
        if (std::isfinite(v)) top = std::max(top, v);
    error_axes.y_min = 0.0;
    error_axes.y_max = 1.6 * top;
    draw_line_chart(
        image, cv::Rect(0, 0, half, options.height), error_axes,
        {dots(p.x, p.median, kLightBlue, "median error, each run"),
         line(rows, &CountSummary::median_error_m, 1.0, kBlue, "median over runs"),
         line(rows, &CountSummary::rms_error_m, 1.0, kOrange, "RMS error, median over runs")});

    ChartAxes within_axes;
    within_axes.title = "Estimates within 3 sigma" + suffix;
    within_axes.x_label = "particles";
    within_axes.y_label = "within 3 sigma (%)";
    within_axes.log_x = true;
    within_axes.x_ticks = counts;
    within_axes.y_min = 0.0;
    within_axes.y_max = 105.0;
    draw_line_chart(image, cv::Rect(half, 0, options.width - half, options.height), within_axes,
                    {dots(p.x, p.within, kLightGreen, "each run"),
                     line(rows, &CountSummary::within_3sigma, 100.0, kGreen, "mean over runs")},
                    {{99.73, "consistent covariance: 99.7 %", kGrey}});
    written.push_back(dir + "/accuracy.png");
    tools::save_png(written.back(), image);
  }

  // Fig. 1.6: timing against the particle count.
  {
    cv::Mat image(options.height, options.width, CV_8UC3, cv::Scalar(255, 255, 255));
    const RunPoints p = run_points(runs, false);
    ChartAxes axes;
    axes.title = "Filter time per frame" + suffix;
    axes.x_label = "particles";
    axes.y_label = "ms per frame";
    axes.x_ticks = nice_ticks(0.0, counts.empty() ? 1.0 : counts.back(), 8);
    axes.x_min = 0.0;
    axes.y_min = 0.0;
    std::vector<ChartReference> refs;
    double top = 1.0;
    for (const double v : p.ms) top = std::max(top, v);
    const double budget = 1000.0 / options.frame_rate_hz;
    if (budget <= 2.0 * top)  // only when it is in the picture's range
      refs.push_back(
          {budget,
           "real time at " + std::to_string(static_cast<int>(options.frame_rate_hz)) + " Hz",
           kRed});
    draw_line_chart(
        image, cv::Rect(0, 0, options.width, options.height), axes,
        {dots(p.x, p.ms, kLightBlue, "each run"),
         line(rows, &CountSummary::ms_per_frame, 1.0, kBlue, "filter step, mean over runs"),
         line(rows, &CountSummary::wall_ms_per_frame, 1.0, kGrey, "wall clock incl. decoding")},
        refs);
    written.push_back(dir + "/timing.png");
    tools::save_png(written.back(), image);
  }
  return written;
}

}  // namespace raymcl::eval
