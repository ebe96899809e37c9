#pragma once
/// \file bar_chart.hpp
/// Stacked bars drawn with OpenCV: one bar per case, one coloured segment per part of its total
/// (e.g. the stages of a filter step, Fallon et al. fig. 1.9), the total printed above each bar,
/// each bar's label turned under it, and an optional dashed reference line (a time budget).
#include <cmath>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "chart_primitives.hpp"

namespace raymcl::chart {

/// One part of every bar, bottom to top.
struct BarSegment {
  std::string name;           ///< Legend text.
  cv::Scalar color{0, 0, 0};  ///< BGR.
};

/// One bar.
struct Bar {
  std::string label;           ///< Turned under the bar (thinned out when bars are narrow).
  std::vector<double> values;  ///< One per segment, bottom to top (≥ 0; others count as 0).
  std::string total_text;      ///< Printed above the bar ("" = the sum, as tick_text).
};

struct BarChart {
  std::string title;                 ///< First line, top left.
  std::string subtitle;              ///< Second line (e.g. what all bars share).
  std::string y_label;               ///< Turned, left of the axis.
  std::vector<BarSegment> segments;  ///< Legend, top right.
  std::vector<Bar> bars;
  double y_max = 0.0;           ///< Top of the axis (≤ 0 = fit the tallest bar and its text).
  double reference_y = NAN;     ///< A dashed line at this value (NaN = none) ...
  std::string reference_label;  ///< ... and its legend entry.
};

/// Draws `chart` on a white `width`×`height` image (at least 200×200, else
/// std::invalid_argument). Bars taller than y_max are cut at the top, their total marked " ^".
cv::Mat draw_bar_chart(const BarChart& chart, int width, int height);

}  // namespace raymcl::chart
