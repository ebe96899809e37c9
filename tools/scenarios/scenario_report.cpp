#include "scenario_report.hpp"

#include <cmath>

#include "json_text.hpp"
#include "text_format.hpp"

namespace raymcl::scenarios {

namespace {

using tools::format;
using tools::json_number;
using tools::json_string;

std::string seconds(double s) {
  if (std::isnan(s)) return "—";
  if (std::isinf(s)) return "never";
  return format("%.1f", s);
}

std::string percent(double share) {
  return std::isnan(share) ? "—" : format("%.1f", 100.0 * share);
}

std::string metres(double m) { return std::isnan(m) ? "—" : format("%.3f", m); }

std::string recoveries(const ScenarioMetrics& m) {
  if (m.recover_s.empty()) return "—";
  std::string s;
  for (std::size_t i = 0; i < m.recover_s.size(); ++i)
    s += (i ? ", " : "") + seconds(m.recover_s[i]);
  return s;
}

/// JSON has no infinity: "never" is null, like NaN, but said in its own key.
std::string json_seconds(double s) { return std::isinf(s) ? "null" : json_number(s, "%.3f"); }

}  // namespace

void write_table(std::ostream& out, const std::vector<ScenarioRun>& runs) {
  out << "| scenario | frames | median (m) | p95 (m) | within 3σ (%) | TRACKING (%) | particles "
         "(median) "
         "| searches (while tracked) | switches | converge (s) | recover after kidnap (s) | replay "
         "(frames/s) | generate (s) |\n"
      << "|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|\n";
  for (const ScenarioRun& r : runs) {
    const ScenarioMetrics& m = r.metrics;
    const std::string generate =
        format("%.0f%s", r.recording.generate_seconds, r.recording.reused ? " (cached)" : "");
    if (!r.error.empty()) {
      out << "| " << r.spec.name << " | failed: " << r.error << " | | | | | | | | | | | "
          << generate << " |\n";
      continue;
    }
    out << "| " << r.spec.name << " | " << m.frames << " | " << metres(m.median_error_m) << " | "
        << metres(m.p95_error_m) << " | " << percent(m.within_3sigma) << " | "
        << percent(m.tracking_share) << " | "
        << (std::isnan(m.particles_median) ? "—" : format("%.0f", m.particles_median)) << " | "
        << m.searches << " (" << m.searches_while_tracked << ") | " << m.switches << " | "
        << seconds(m.converge_s) << " | " << recoveries(m) << " | "
        << (std::isnan(r.replay_fps) ? "—" : format("%.1f", r.replay_fps)) << " | " << generate
        << " |\n";
  }
  const FalseAlarms alarms = false_alarms(runs);
  if (alarms.runs > 0)
    out << "\nfalse alarms: " << alarms.searches << " searches in " << alarms.runs
        << " runs started from their pose and never kidnapped, over "
        << format("%.1f", alarms.tracked_minutes) << " min of tracked log time ("
        << format("%.1f", alarms.per_hour()) << " per hour)\n";
}

FalseAlarms false_alarms(const std::vector<ScenarioRun>& runs) {
  FalseAlarms alarms;
  for (const ScenarioRun& r : runs) {
    if (!r.error.empty() || r.spec.init != InitKind::kPose || !r.metrics.recover_s.empty())
      continue;
    ++alarms.runs;
    alarms.searches += r.metrics.searches_while_tracked;
    alarms.tracked_minutes += r.metrics.tracked_minutes;
  }
  return alarms;
}

void write_json(std::ostream& out, const std::string& map, const std::string& config,
                const std::vector<ScenarioRun>& runs) {
  out << "{\n  \"map\": " << json_string(map) << ",\n  \"config\": " << json_string(config)
      << ",\n  \"runs\": [";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const ScenarioRun& r = runs[i];
    const ScenarioMetrics& m = r.metrics;
    out << (i ? "," : "") << "\n    {\"scenario\": " << json_string(r.spec.name)
        << ", \"group\": " << json_string(std::string(1, r.spec.group))
        << ", \"summary\": " << json_string(r.spec.summary)
        << ", \"init\": " << json_string(r.spec.init == InitKind::kGlobal ? "global" : "pose")
        << ", \"localizer_map\": " << json_string(r.map)
        << ", \"recording\": " << json_string(r.recording.dir)
        << ", \"replay_dir\": " << json_string(r.replay_dir)
        << ", \"error\": " << json_string(r.error) << ",\n     \"frames\": " << m.frames
        << ", \"median_error_m\": " << json_number(m.median_error_m)
        << ", \"p95_error_m\": " << json_number(m.p95_error_m)
        << ", \"within_3sigma\": " << json_number(m.within_3sigma)
        << ", \"tracking_share\": " << json_number(m.tracking_share)
        << ", \"particles_median\": " << json_number(m.particles_median)
        << ", \"searches\": " << m.searches
        << ", \"searches_while_tracked\": " << m.searches_while_tracked
        << ", \"switches\": " << m.switches
        << ", \"tracked_minutes\": " << json_number(m.tracked_minutes, "%.3f")
        << ", \"converge_s\": " << json_seconds(m.converge_s)
        << ", \"converged\": " << (std::isfinite(m.converge_s) ? "true" : "false")
        << ", \"recover_s\": [";
    for (std::size_t k = 0; k < m.recover_s.size(); ++k)
      out << (k ? ", " : "") << json_seconds(m.recover_s[k]);
    out << "], \"recovered\": [";
    for (std::size_t k = 0; k < m.recover_s.size(); ++k)
      out << (k ? ", " : "") << (std::isfinite(m.recover_s[k]) ? "true" : "false");
    out << "], \"body_estimates\": " << (m.body_estimates ? "true" : "false")
        << ", \"replay_fps\": " << json_number(r.replay_fps)
        << ", \"replay_seconds\": " << json_number(r.replay_seconds, "%.3f")
        << ", \"generate_seconds\": " << json_number(r.recording.generate_seconds, "%.3f")
        << ", \"cached\": " << (r.recording.reused ? "true" : "false") << ",\n     \"sim_args\": [";
    for (std::size_t a = 0; a < r.spec.sim_args.size(); ++a)
      out << (a ? ", " : "") << json_string(r.spec.sim_args[a]);
    out << "]}";
  }
  out << "\n  ]\n}\n";
}

}  // namespace raymcl::scenarios
