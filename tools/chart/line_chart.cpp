#include "line_chart.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <opencv2/imgproc.hpp>

namespace raymcl::chart {

namespace {

const cv::Scalar kInk(40, 40, 40);
const cv::Scalar kGrid(225, 225, 225);

void triangle_marker(cv::Mat& img, cv::Point at, int r, const cv::Scalar& color, bool up,
                     int thickness) {
  const int s = up ? -1 : 1;
  std::vector<cv::Point> tri{
      {at.x, at.y + s * r}, {at.x - r, at.y - s * r}, {at.x + r, at.y - s * r}};
  cv::polylines(img, tri, true, color, thickness, cv::LINE_AA);
}

}  // namespace

void draw_line_chart(cv::Mat& image, const cv::Rect& area, const ChartAxes& axes,
                     const std::vector<ChartSeries>& series,
                     const std::vector<ChartReference>& references) {
  cv::Mat canvas = image(area);
  canvas.setTo(cv::Scalar(255, 255, 255));
  const double scale = std::clamp(std::min(area.width / 540.0, area.height / 420.0), 0.5, 3.0);
  const double font = 0.5 * scale;
  const int thin = std::max(1, static_cast<int>(std::lround(scale)));
  const int text_h = cv::getTextSize("0", kFont, font, thin, nullptr).height;

  // Data ranges.
  double x_lo = INFINITY, x_hi = -INFINITY, y_lo = INFINITY, y_hi = -INFINITY;
  for (const ChartSeries& s : series)
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]) || (axes.log_x && s.x[i] <= 0)) continue;
      x_lo = std::min(x_lo, s.x[i]);
      x_hi = std::max(x_hi, s.x[i]);
      y_lo = std::min(y_lo, s.y[i]);
      y_hi = std::max(y_hi, s.y[i]);
    }
  for (const ChartReference& r : references) {
    y_lo = std::min(y_lo, r.y);
    y_hi = std::max(y_hi, r.y);
  }
  if (!std::isfinite(x_lo)) x_lo = 1, x_hi = 10;
  if (!std::isfinite(y_lo)) y_lo = 0, y_hi = 1;
  const auto fx = [&](double x) { return axes.log_x ? std::log10(x) : x; };
  double u_lo = fx(std::isfinite(axes.x_min) ? axes.x_min : x_lo);
  double u_hi = fx(std::isfinite(axes.x_max) ? axes.x_max : x_hi);
  if (u_hi - u_lo < 1e-9) u_lo -= 0.5, u_hi += 0.5;
  if (!std::isfinite(axes.x_min) || !std::isfinite(axes.x_max)) {
    const double pad = 0.06 * (u_hi - u_lo);
    if (!std::isfinite(axes.x_min)) u_lo -= pad;
    if (!std::isfinite(axes.x_max)) u_hi += pad;
  }
  double v_lo = std::isfinite(axes.y_min) ? axes.y_min : (y_lo >= 0 ? 0.0 : y_lo);
  double v_hi = std::isfinite(axes.y_max) ? axes.y_max : y_hi + 0.08 * (y_hi - v_lo);
  if (v_hi - v_lo < 1e-12) v_hi = v_lo + 1.0;

  // Plot rectangle inside the area: room for the title, tick labels and axis labels.
  const int left = static_cast<int>(70 * scale), right = static_cast<int>(20 * scale);
  const int top = static_cast<int>(3.2 * text_h + 10 * scale),
            bottom = static_cast<int>(5.5 * text_h + 10 * scale);
  const cv::Rect plot(left, top, std::max(10, area.width - left - right),
                      std::max(10, area.height - top - bottom));
  const auto px = [&](double x) {
    return plot.x + static_cast<int>(std::lround((fx(x) - u_lo) / (u_hi - u_lo) * plot.width));
  };
  const auto py = [&](double y) {
    return plot.y + plot.height -
           static_cast<int>(std::lround((y - v_lo) / (v_hi - v_lo) * plot.height));
  };

  // Ticks and grid.
  std::vector<double> xt = axes.x_ticks;
  if (xt.empty()) {
    if (axes.log_x) {
      for (int e = static_cast<int>(std::floor(u_lo)); e <= static_cast<int>(std::ceil(u_hi)); ++e)
        for (const double m : {1.0, 2.0, 5.0}) xt.push_back(m * std::pow(10.0, e));
    } else {
      xt = nice_ticks(u_lo, u_hi, 7);
    }
  }
  for (const double t : xt) {
    if ((axes.log_x && t <= 0) || fx(t) < u_lo - 1e-9 || fx(t) > u_hi + 1e-9) continue;
    const int x = px(t);
    cv::line(canvas, {x, plot.y}, {x, plot.y + plot.height}, kGrid, 1);
    cv::line(canvas, {x, plot.y + plot.height}, {x, plot.y + plot.height + 5 * thin}, kInk, thin);
    put_text(canvas, tick_text(t), {x, plot.y + plot.height + 6 * thin + text_h + 4}, font, kInk,
             thin, 0.5);
  }
  for (const double t : nice_ticks(v_lo, v_hi, 6)) {
    const int y = py(t);
    cv::line(canvas, {plot.x, y}, {plot.x + plot.width, y}, kGrid, 1);
    cv::line(canvas, {plot.x - 5 * thin, y}, {plot.x, y}, kInk, thin);
    put_text(canvas, tick_text(t), {plot.x - 8 * thin, y}, font, kInk, thin, 1.0, 0.5);
  }
  cv::rectangle(canvas, plot, kInk, thin);

  // Reference lines (their labels count as data for the legend placement).
  std::vector<cv::Point> reference_labels;
  for (const ChartReference& r : references) {
    if (r.y < v_lo || r.y > v_hi) continue;
    const int y = py(r.y);
    dashed_line(canvas, {plot.x, y}, {plot.x + plot.width, y}, r.color, thin,
                static_cast<int>(8 * scale));
    put_text(canvas, r.label, {plot.x + 6 * thin, y - 4 * thin}, 0.85 * font, r.color, thin);
    const int w = cv::getTextSize(r.label, kFont, 0.85 * font, thin, nullptr).width;
    for (int k = 0; k <= 8; ++k)
      reference_labels.emplace_back(plot.x + 6 * thin + w * k / 8, y - 4 * thin - text_h / 2);
  }

  // Series, clipped to the plot; out-of-range points pinned to the edge as hollow triangles.
  cv::Mat inner = canvas;
  std::vector<cv::Point> occupied = reference_labels;  // what the legend should not cover
  for (const ChartSeries& s : series) {
    const int thickness = std::max(1, static_cast<int>(std::lround(s.thickness * scale)));
    const int radius = static_cast<int>(std::lround(s.marker_radius * scale));
    std::vector<cv::Point> points;
    std::vector<int> pinned;  // -1 below, 0 inside, +1 above
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]) || (axes.log_x && s.x[i] <= 0)) continue;
      const double y = std::clamp(s.y[i], v_lo, v_hi);
      points.emplace_back(px(s.x[i]), py(y));
      pinned.push_back(s.y[i] > v_hi ? 1 : s.y[i] < v_lo ? -1 : 0);
    }
    if (s.line && points.size() > 1)
      cv::polylines(inner, points, false, s.color, thickness, cv::LINE_AA);
    for (std::size_t i = 0; i < points.size(); ++i) {
      occupied.push_back(points[i]);
      if (s.line && i + 1 < points.size())
        for (int k = 1; k < 16; ++k)
          occupied.push_back(points[i] + (points[i + 1] - points[i]) * (k / 16.0));
    }
    if (radius > 0)
      for (std::size_t i = 0; i < points.size(); ++i) {
        if (pinned[i] != 0)
          triangle_marker(inner, points[i] + cv::Point(0, pinned[i] > 0 ? radius : -radius), radius,
                          s.color, pinned[i] > 0, thin);
        else
          cv::circle(inner, points[i], radius, s.color, s.filled ? cv::FILLED : thin, cv::LINE_AA);
      }
  }

  // Title and axis labels.
  put_text(canvas, axes.title, {area.width / 2, static_cast<int>(6 * scale) + text_h + 4},
           1.15 * font, kInk, thin + (scale > 1.2 ? 1 : 0), 0.5);
  put_text(canvas, axes.x_label,
           {plot.x + plot.width / 2, area.height - static_cast<int>(8 * scale)}, font, kInk, thin,
           0.5);
  {
    // The y label reads bottom to top, centred on the plot's height, at the left edge.
    const int label_w = cv::getTextSize(axes.y_label, kFont, font, thin, nullptr).width;
    const int bottom_end = std::min(area.height, plot.y + plot.height / 2 + label_w / 2);
    put_vertical_text(canvas, axes.y_label, {static_cast<int>(4 * scale) + text_h, bottom_end},
                      false, font, kInk, thin);
  }

  // Legend, top right inside the plot.
  std::vector<const ChartSeries*> entries;
  for (const ChartSeries& s : series)
    if (!s.label.empty()) entries.push_back(&s);
  if (!entries.empty()) {
    int width = 0;
    for (const ChartSeries* s : entries)
      width = std::max(width, cv::getTextSize(s->label, kFont, 0.9 * font, thin, nullptr).width);
    const int row = static_cast<int>(text_h * 1.9), swatch = static_cast<int>(26 * scale);
    const int pad = static_cast<int>(8 * scale);
    const cv::Size box_size(width + swatch + static_cast<int>(16 * scale),
                            row * static_cast<int>(entries.size()) + row / 2);
    // The corner that hides the fewest data (ties: top right, top left, bottom right, bottom left).
    const int x_right = plot.x + plot.width - box_size.width - pad, x_left = plot.x + pad;
    const int y_top = plot.y + pad, y_bottom = plot.y + plot.height - box_size.height - pad;
    cv::Rect box;
    std::size_t best = SIZE_MAX;
    for (const cv::Point corner : {cv::Point(x_right, y_top), cv::Point(x_left, y_top),
                                   cv::Point(x_right, y_bottom), cv::Point(x_left, y_bottom)}) {
      const cv::Rect candidate(corner, box_size);
      const std::size_t hidden = static_cast<std::size_t>(
          std::count_if(occupied.begin(), occupied.end(),
                        [&](const cv::Point& q) { return candidate.contains(q); }));
      if (hidden < best) best = hidden, box = candidate;
    }
    cv::rectangle(canvas, box, cv::Scalar(255, 255, 255), cv::FILLED);
    cv::rectangle(canvas, box, cv::Scalar(180, 180, 180), 1);
    for (std::size_t i = 0; i < entries.size(); ++i) {
      const ChartSeries& s = *entries[i];
      const int y = box.y + row * static_cast<int>(i) + row * 3 / 4;
      const cv::Point a(box.x + static_cast<int>(6 * scale), y),
          b(a.x + swatch - static_cast<int>(6 * scale), y);
      if (s.line)
        cv::line(canvas, a, b, s.color, std::max(1, static_cast<int>(s.thickness * scale)),
                 cv::LINE_AA);
      if (s.marker_radius > 0)
        cv::circle(canvas, (a + b) / 2, static_cast<int>(s.marker_radius * scale), s.color,
                   s.filled ? cv::FILLED : thin, cv::LINE_AA);
      put_text(canvas, s.label, {b.x + static_cast<int>(8 * scale), y}, 0.9 * font, kInk, thin, 0.0,
               0.5);
    }
  }
}

}  // namespace raymcl::chart
