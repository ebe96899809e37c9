// The --png chart: one stacked bar per configuration (Fallon et al. fig. 1.9 style), drawn with OpenCV.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench.hpp"

namespace raymcl::bench {
namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

// Stage colours (BGR), bottom to top of each bar.
const cv::Scalar kStageColors[5] = {
    {180, 119, 31},   // predict: blue
    {14, 127, 255},   // raycast (+ fused scoring): orange
    {44, 160, 44},    // score (normalisation): green
    {40, 39, 214},    // resample: red
    {189, 103, 148},  // estimate: purple
};
const char* const kStageNames[5] = {"predict", "raycast", "score", "resample", "estimate"};

std::string format(const char* fmt, auto... args) {
  char buffer[128];
  std::snprintf(buffer, sizeof buffer, fmt, args...);
  return buffer;
}

double stage_ms(const ConfigResult& r, int stage) {
  switch (stage) {
    case 0:
      return r.ms.predict.median;
    case 1:
      return r.ms.raycast.median;
    case 2:
      return r.ms.score.median;
    case 3:
      return r.ms.resample.median;
    default:
      return r.ms.estimate.median;
  }
}

// A round tick step (1, 2 or 5 × 10^k) giving about `ticks` intervals up to `range`.
double nice_step(double range, int ticks) {
  const double raw = range / ticks;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0})
    if (m * power >= raw) return m * power;
  return 10.0 * power;
}

// Vertical text reading bottom to top. anchor is the middle of its bottom end (top_anchored =
// false) or of its top end (true). Clipped to the canvas.
void put_vertical_text(cv::Mat& canvas, const std::string& text, cv::Point anchor,
                       bool top_anchored, double scale, const cv::Scalar& color) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, kFont, scale, 1, &baseline);
  cv::Mat mask(size.height + baseline + 2, size.width + 2, CV_8UC1, cv::Scalar(0));
  cv::putText(mask, text, {1, size.height + 1}, kFont, scale, cv::Scalar(255), 1, cv::LINE_AA);
  cv::rotate(mask, mask, cv::ROTATE_90_COUNTERCLOCKWISE);
  const cv::Point origin(anchor.x - mask.cols / 2, top_anchored ? anchor.y : anchor.y - mask.rows);
  const cv::Rect target = cv::Rect(origin, mask.size()) & cv::Rect(0, 0, canvas.cols, canvas.rows);
  if (target.empty()) return;
  const cv::Rect source(target.tl() - origin, target.size());
  canvas(target).setTo(color, mask(source));
}

// The fields that tell configurations apart go under each bar; the rest into the subtitle.
struct Labels {
  std::vector<std::string> bars;
  std::string constant;
};

Labels make_labels(const std::vector<ConfigResult>& results) {
  const auto fields = [](const ConfigResult& r) {
    return std::vector<std::string>{
        r.map_name, format("N=%d", r.particles), format("%dx%d", r.size.width, r.size.height),
        format("%dt", r.threads), r.spread == Spread::kTracking ? "tracking" : "global"};
  };
  const std::size_t count = 5;
  std::vector<bool> varies(count, false);
  for (const auto& r : results)
    for (std::size_t f = 0; f < count; ++f)
      varies[f] = varies[f] || fields(r)[f] != fields(results[0])[f];
  Labels labels;
  for (const auto& r : results) {
    const auto fs = fields(r);
    std::string label;
    for (std::size_t f = 0; f < count; ++f)
      if (varies[f]) label += (label.empty() ? "" : " ") + fs[f];
    labels.bars.push_back(label);
  }
  if (!results.empty()) {
    const auto fs = fields(results[0]);
    for (std::size_t f = 0; f < count; ++f)
      if (!varies[f]) labels.constant += (labels.constant.empty() ? "" : ", ") + fs[f];
  }
  return labels;
}

std::string total_label(const ConfigResult& r) {
  return format(r.ms.total.median < 10.0 ? "%.2f" : "%.0f", r.ms.total.median);
}

}  // namespace

void write_chart(const std::vector<ConfigResult>& results, const std::string& path, int width,
                 int height, double y_max_ms) {
  if (width < 200 || height < 200)
    throw std::runtime_error(path + ": chart must be at least 200x200");
  cv::Mat canvas(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Scalar black(0, 0, 0), grey(210, 210, 210), dark(90, 90, 90), red(0, 0, 200);
  constexpr double kLabelScale = 0.35;

  const Labels labels = make_labels(results);
  int longest = 0;
  for (const std::string& label : labels.bars) {
    int baseline = 0;
    longest = std::max(longest, cv::getTextSize(label, kFont, kLabelScale, 1, &baseline).width);
  }
  // Room under the plot for the turned labels, within reason.
  const int left = 70, right = 20, top = 60;
  const int bottom = std::clamp(longest + 14, 30, height / 2);
  const cv::Rect plot(left, top, width - left - right, height - top - bottom);

  double stacked_max = 0.0;
  for (const auto& r : results) {
    double sum = 0.0;
    for (int s = 0; s < 5; ++s) sum += stage_ms(r, s);
    stacked_max = std::max({stacked_max, sum, r.ms.total.median});
  }
  // Headroom for the turned total printed above the tallest bar.
  int total_text = 0;
  for (const auto& r : results) {
    int baseline = 0;
    total_text = std::max(total_text,
                          cv::getTextSize(total_label(r), kFont, kLabelScale, 1, &baseline).width);
  }
  const double headroom = std::min(0.5, (total_text + 8.0) / std::max(plot.height, 1));
  const double y_max = y_max_ms > 0.0 ? y_max_ms : std::max(stacked_max / (1.0 - headroom), 1e-3);
  const auto y_of = [&](double ms) {
    return plot.y + plot.height -
           static_cast<int>(std::lround(std::min(ms, y_max) / y_max * plot.height));
  };

  cv::putText(canvas, "raymcl-bench: median ms per filter step, stacked by stage", {left, 22},
              kFont, 0.6, black, 1, cv::LINE_AA);
  if (!labels.constant.empty())
    cv::putText(canvas, labels.constant, {left, 46}, kFont, 0.45, dark, 1, cv::LINE_AA);
  // Legend, top right: the stages, then the 10 Hz budget line.
  int x = width - right;
  {
    int baseline = 0;
    const char* text = "100 ms (10 Hz)";
    const int tw = cv::getTextSize(text, kFont, 0.45, 1, &baseline).width;
    x -= tw + 26;
    cv::line(canvas, {x, 42}, {x + 6, 42}, red, 1);
    cv::line(canvas, {x + 10, 42}, {x + 16, 42}, red, 1);
    cv::putText(canvas, text, {x + 20, 47}, kFont, 0.45, black, 1, cv::LINE_AA);
  }
  for (int s = 4; s >= 0; --s) {
    int baseline = 0;
    const int tw = cv::getTextSize(kStageNames[s], kFont, 0.45, 1, &baseline).width;
    x -= tw + 22;
    cv::rectangle(canvas, cv::Rect(x, 36, 12, 12), kStageColors[s], cv::FILLED);
    cv::putText(canvas, kStageNames[s], {x + 16, 47}, kFont, 0.45, black, 1, cv::LINE_AA);
  }

  // Grid and y axis.
  const double step = nice_step(y_max, 6);
  for (double v = 0.0; v <= y_max + 1e-9 * y_max; v += step) {
    const int y = y_of(v);
    cv::line(canvas, {plot.x, y}, {plot.x + plot.width, y}, grey, 1);
    const std::string label = step < 1.0 ? format("%.2g", v) : format("%g", v);
    int baseline = 0;
    const int tw = cv::getTextSize(label, kFont, 0.4, 1, &baseline).width;
    cv::putText(canvas, label, {plot.x - 6 - tw, y + 4}, kFont, 0.4, black, 1, cv::LINE_AA);
  }
  put_vertical_text(canvas, "ms", {16, plot.y + plot.height / 2}, false, 0.5, black);
  // The 10 Hz budget of Fallon et al.'s fig 1.9: a step under this line keeps up with the camera.
  if (y_max > 100.0) {
    const int y = y_of(100.0);
    for (int xd = plot.x; xd < plot.x + plot.width; xd += 12)
      cv::line(canvas, {xd, y}, {std::min(xd + 6, plot.x + plot.width), y}, red, 1);
  }

  const int n = static_cast<int>(results.size());
  if (n > 0) {
    const double slot = static_cast<double>(plot.width) / n;
    const int bar_w = std::max(1, static_cast<int>(slot * 0.7));
    // Labels are ~12 px tall once turned; thin them out when the bars are narrower.
    const int label_every = std::max(1, static_cast<int>(std::ceil(12.0 / slot)));
    for (int i = 0; i < n; ++i) {
      const ConfigResult& r = results[static_cast<std::size_t>(i)];
      const int cx = plot.x + static_cast<int>((i + 0.5) * slot);
      double base = 0.0;
      for (int s = 0; s < 5; ++s) {
        const double ms = stage_ms(r, s);
        const int y0 = y_of(base), y1 = y_of(base + ms);
        if (y0 > y1)
          cv::rectangle(canvas, cv::Rect(cx - bar_w / 2, y1, bar_w, y0 - y1), kStageColors[s],
                        cv::FILLED);
        base += ms;
      }
      const bool clipped = base > y_max;
      const std::string total = total_label(r) + (clipped ? " ^" : "");
      put_vertical_text(canvas, total, {cx, y_of(base) - 3}, false, kLabelScale,
                        clipped ? red : dark);
      if (i % label_every == 0)
        put_vertical_text(canvas, labels.bars[static_cast<std::size_t>(i)],
                          {cx, plot.y + plot.height + 6}, true, kLabelScale, black);
    }
  }
  cv::rectangle(canvas, plot, black, 1);

  bool written = false;
  try {
    written = cv::imwrite(path, canvas);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path + ": cannot write PNG (" + e.msg + ")");
  }
  if (!written) throw std::runtime_error(path + ": cannot write PNG");
}

}  // namespace raymcl::bench
