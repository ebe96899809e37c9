#include "eval_report.hpp"

#include <cmath>
#include <map>
#include <ostream>

#include "json_text.hpp"
#include "text_format.hpp"

namespace raymcl::eval {

namespace {

using tools::json_number;
using tools::json_string;

/// A table cell: `x` printed with `format`, or a dash when it is not finite.
std::string cell(double x, const char* format) {
  if (!std::isfinite(x)) return "–";
  return tools::format(format, x);
}

double mean_of(const std::vector<double>& v) {
  if (v.empty()) return std::nan("");
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

}  // namespace

std::vector<CountSummary> summarize(const std::vector<RunRecord>& runs) {
  std::map<int, std::vector<const RunRecord*>> by_count;
  for (const RunRecord& r : runs) by_count[r.spec.particles].push_back(&r);
  std::vector<CountSummary> rows;
  for (const auto& [particles, records] : by_count) {
    CountSummary s;
    s.particles = particles;
    std::vector<double> median, rms, rot, within, ms, wall;
    for (const RunRecord* r : records) {
      if (!r->ok) {
        ++s.failed;
        ++s.lost;
        continue;
      }
      ++s.runs;
      const service::RunMetrics& m = r->result.metrics;
      s.lost += m.lost ? 1 : 0;
      // A run without any matched estimate has NaN errors: it counts as lost, not in medians.
      if (std::isfinite(m.median_error_m)) {
        median.push_back(m.median_error_m);
        rms.push_back(m.rms_error_m);
        rot.push_back(m.median_rot_deg);
        within.push_back(m.within_3sigma);
      }
      ms.push_back(m.ms_per_frame);
      wall.push_back(r->result.wall_ms_per_frame);
    }
    s.median_error_m = service::median_of(median);
    s.rms_error_m = service::median_of(rms);
    s.median_rot_deg = service::median_of(rot);
    s.within_3sigma = mean_of(within);
    s.ms_per_frame = mean_of(ms);
    s.wall_ms_per_frame = mean_of(wall);
    rows.push_back(s);
  }
  return rows;
}

void write_markdown_table(std::ostream& out, const std::vector<CountSummary>& rows) {
  out << "| particles | runs | median error (m) | RMS error (m) | median rot (deg) | within 3σ (%) "
         "| lost runs | ms/frame |\n";
  out << "|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const CountSummary& s : rows) {
    const int total = s.runs + s.failed;
    out << "| " << s.particles << " | " << s.runs;
    if (s.failed > 0) out << " (+" << s.failed << " failed)";
    out << " | " << cell(s.median_error_m, "%.3f") << " | " << cell(s.rms_error_m, "%.3f") << " | "
        << cell(s.median_rot_deg, "%.2f") << " | " << cell(100.0 * s.within_3sigma, "%.1f") << " | "
        << s.lost << "/" << total << " | " << cell(s.ms_per_frame, "%.2f") << " |\n";
  }
}

void write_runs_json(std::ostream& out, const std::vector<RunRecord>& runs) {
  out << "[\n";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const RunRecord& r = runs[i];
    const service::RunMetrics& m = r.result.metrics;
    const double nan = std::nan("");
    out << "  {\"particles\": " << r.spec.particles << ", \"seed\": " << r.spec.seed
        << ", \"ok\": " << (r.ok ? "true" : "false");
    out << ", \"median_error_m\": " << json_number(r.ok ? m.median_error_m : nan)
        << ", \"rms_error_m\": " << json_number(r.ok ? m.rms_error_m : nan)
        << ", \"median_rot_deg\": " << json_number(r.ok ? m.median_rot_deg : nan)
        << ", \"within_3sigma\": " << json_number(r.ok ? m.within_3sigma : nan)
        << ", \"lost\": " << ((!r.ok || m.lost) ? "true" : "false")
        << ", \"ms_per_frame\": " << json_number(r.ok ? m.ms_per_frame : nan)
        << ", \"wall_ms_per_frame\": " << json_number(r.ok ? r.result.wall_ms_per_frame : nan)
        << ", \"frames\": " << (r.ok ? r.result.frames : 0)
        << ", \"matched\": " << (r.ok ? m.matched : 0)
        << ", \"longest_off_s\": " << json_number(r.ok ? m.longest_off_s : nan);
    if (!r.ok) out << ", \"error\": " << json_string(r.error);
    out << "}" << (i + 1 < runs.size() ? "," : "") << "\n";
  }
  out << "]\n";
}

}  // namespace raymcl::eval
