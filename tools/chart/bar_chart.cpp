#include "bar_chart.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace raymcl::chart {

namespace {

constexpr double kLabelScale = 0.35;

double bar_sum(const Bar& bar) {
  double sum = 0.0;
  for (const double v : bar.values)
    if (std::isfinite(v) && v > 0.0) sum += v;
  return sum;
}

std::string total_text(const Bar& bar) {
  return bar.total_text.empty() ? tick_text(bar_sum(bar)) : bar.total_text;
}

int text_width(const std::string& text, double scale) {
  int baseline = 0;
  return cv::getTextSize(text, kFont, scale, 1, &baseline).width;
}

}  // namespace

cv::Mat draw_bar_chart(const BarChart& chart, int width, int height) {
  if (width < 200 || height < 200)
    throw std::invalid_argument("a bar chart must be at least 200x200 pixels");
  cv::Mat canvas(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Scalar black(0, 0, 0), grey(210, 210, 210), dark(90, 90, 90), red(0, 0, 200);

  int longest_label = 0, widest_total = 0;
  double tallest = 0.0;
  for (const Bar& bar : chart.bars) {
    longest_label = std::max(longest_label, text_width(bar.label, kLabelScale));
    widest_total = std::max(widest_total, text_width(total_text(bar), kLabelScale));
    tallest = std::max(tallest, bar_sum(bar));
  }
  // Room under the plot for the turned labels, within reason.
  const int left = 70, right = 20, top = 60;
  const int bottom = std::clamp(longest_label + 14, 30, height / 2);
  const cv::Rect plot(left, top, width - left - right, height - top - bottom);
  // Headroom for the turned total above the tallest bar.
  const double headroom = std::min(0.5, (widest_total + 8.0) / std::max(plot.height, 1));
  const double y_max = chart.y_max > 0.0 ? chart.y_max : std::max(tallest / (1.0 - headroom), 1e-3);
  const auto y_of = [&](double v) {
    return plot.y + plot.height -
           static_cast<int>(std::lround(std::clamp(v, 0.0, y_max) / y_max * plot.height));
  };

  put_text(canvas, chart.title, {left, 22}, 0.6, black, 1);
  if (!chart.subtitle.empty()) put_text(canvas, chart.subtitle, {left, 46}, 0.45, dark, 1);
  // Legend, top right: the segments, then the reference line.
  int x = width - right;
  const bool has_reference = std::isfinite(chart.reference_y);
  if (has_reference) {
    x -= text_width(chart.reference_label, 0.45) + 26;
    dashed_line(canvas, {x, 42}, {x + 16, 42}, red, 1, 6);
    put_text(canvas, chart.reference_label, {x + 20, 47}, 0.45, black, 1);
  }
  for (auto s = chart.segments.rbegin(); s != chart.segments.rend(); ++s) {
    x -= text_width(s->name, 0.45) + 22;
    cv::rectangle(canvas, cv::Rect(x, 36, 12, 12), s->color, cv::FILLED);
    put_text(canvas, s->name, {x + 16, 47}, 0.45, black, 1);
  }

  // Grid and y axis.
  for (const double v : nice_ticks(0.0, y_max, 6)) {
    const int y = y_of(v);
    cv::line(canvas, {plot.x, y}, {plot.x + plot.width, y}, grey, 1);
    put_text(canvas, tick_text(v), {plot.x - 6, y}, 0.4, black, 1, 1.0, 0.5);
  }
  const int y_label_w = text_width(chart.y_label, 0.5);
  put_vertical_text(canvas, chart.y_label, {16, plot.y + plot.height / 2 + y_label_w / 2}, false,
                    0.5, black);
  if (has_reference && chart.reference_y > 0.0 && chart.reference_y < y_max) {
    const int y = y_of(chart.reference_y);
    dashed_line(canvas, {plot.x, y}, {plot.x + plot.width, y}, red, 1, 6);
  }

  const int n = static_cast<int>(chart.bars.size());
  if (n > 0) {
    const double slot = static_cast<double>(plot.width) / n;
    const int bar_w = std::max(1, static_cast<int>(slot * 0.7));
    // Labels are ~12 px tall once turned; thin them out when the bars are narrower.
    const int label_every = std::max(1, static_cast<int>(std::ceil(12.0 / slot)));
    for (int i = 0; i < n; ++i) {
      const Bar& bar = chart.bars[static_cast<std::size_t>(i)];
      const int cx = plot.x + static_cast<int>((i + 0.5) * slot);
      double base = 0.0;
      for (std::size_t s = 0; s < bar.values.size(); ++s) {
        const double v = std::isfinite(bar.values[s]) ? std::max(bar.values[s], 0.0) : 0.0;
        const int y0 = y_of(base), y1 = y_of(base + v);
        const cv::Scalar color = s < chart.segments.size() ? chart.segments[s].color : dark;
        if (y0 > y1)
          cv::rectangle(canvas, cv::Rect(cx - bar_w / 2, y1, bar_w, y0 - y1), color, cv::FILLED);
        base += v;
      }
      const bool clipped = base > y_max;
      put_vertical_text(canvas, total_text(bar) + (clipped ? " ^" : ""), {cx, y_of(base) - 3},
                        false, kLabelScale, clipped ? red : dark);
      if (i % label_every == 0)
        put_vertical_text(canvas, bar.label, {cx, plot.y + plot.height + 6}, true, kLabelScale,
                          black);
    }
  }
  cv::rectangle(canvas, plot, black, 1);
  return canvas;
}

}  // namespace raymcl::chart
