#pragma once
/// \file line_chart.hpp
/// A small x–y chart drawn with OpenCV into a region of an image: axes with ticks (linear or
/// log x), series of lines and markers, dashed reference lines, a legend. Enough for the
/// Fallon et al.'s figs. 1.5 and 1.6; no plotting library is needed.
#include <cmath>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "chart_primitives.hpp"

namespace raymcl::chart {

struct ChartSeries {
  std::string label;          ///< Legend text ("" = not in the legend).
  cv::Scalar color{0, 0, 0};  ///< BGR.
  std::vector<double> x, y;   ///< Points; non-finite ones are skipped.
  bool line = true;           ///< Join consecutive points.
  int thickness = 2;          ///< Line thickness (pixels at scale 1).
  int marker_radius = 4;      ///< Circle markers (0 = none).
  bool filled = true;         ///< Filled or hollow markers.
};

/// A horizontal dashed line, e.g. the expected 99.7 % or the 100 ms real-time budget.
struct ChartReference {
  double y = 0.0;
  std::string label;
  cv::Scalar color{120, 120, 120};
};

struct ChartAxes {
  std::string title;
  std::string x_label;
  std::string y_label;
  bool log_x = false;               ///< Logarithmic x axis (x must be > 0).
  std::vector<double> x_ticks;      ///< Tick values; empty = automatic.
  double x_min = NAN, x_max = NAN;  ///< NaN = from the data (with a margin).
  double y_min = NAN, y_max = NAN;  ///< NaN = from the data (y_min 0 when all data ≥ 0).
};

/// Draws the chart into `area` of `image` (CV_8UC3). Points above y_max (or below y_min) are
/// pinned to the edge as hollow triangles, so outliers (lost runs) stay visible.
void draw_line_chart(cv::Mat& image, const cv::Rect& area, const ChartAxes& axes,
                     const std::vector<ChartSeries>& series,
                     const std::vector<ChartReference>& references = {});

}  // namespace raymcl::chart
