// The --png chart: one stacked bar per configuration (Fallon et al. fig. 1.9 style), drawn by
// raymcl::chart (tools/chart/bar_chart.hpp).
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "bar_chart.hpp"
#include "bench.hpp"
#include "png_file.hpp"
#include "text_format.hpp"

namespace raymcl::bench {
namespace {

// Stage colours (BGR), bottom to top of each bar.
const cv::Scalar kStageColors[5] = {
    {180, 119, 31},   // predict: blue
    {14, 127, 255},   // raycast (+ fused scoring): orange
    {44, 160, 44},    // score (normalisation): green
    {40, 39, 214},    // resample: red
    {189, 103, 148},  // estimate: purple
};
const char* const kStageNames[5] = {"predict", "raycast", "score", "resample", "estimate"};

using tools::format;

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
  chart::BarChart bars;
  bars.title = "raymcl-bench: median ms per filter step, stacked by stage";
  bars.y_label = "ms";
  for (int s = 0; s < 5; ++s) bars.segments.push_back({kStageNames[s], kStageColors[s]});
  const Labels labels = make_labels(results);
  bars.subtitle = labels.constant;
  for (std::size_t i = 0; i < results.size(); ++i) {
    chart::Bar bar{labels.bars[i], {}, total_label(results[i])};
    for (int s = 0; s < 5; ++s) bar.values.push_back(stage_ms(results[i], s));
    bars.bars.push_back(std::move(bar));
  }
  bars.y_max = y_max_ms;
  // The 10 Hz budget of Fallon et al.'s fig 1.9: a step under this line keeps up with the camera.
  bars.reference_y = 100.0;
  bars.reference_label = "100 ms (10 Hz)";
  tools::save_png(path, chart::draw_bar_chart(bars, width, height));
}

}  // namespace raymcl::bench
