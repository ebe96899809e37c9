// Text outputs of raymcl-bench: one JSON object per line, a terminal table, a Markdown table.
#include <string>

#include "bench.hpp"
#include "json_text.hpp"
#include "text_format.hpp"

namespace raymcl::bench {
namespace {

using tools::format;
using tools::json_string;

// Enough digits that derived quantities (Mrays/s from raycast) can be checked from the text.
std::string num(double v) { return format("%.9g", v); }

std::string stage_object(const StageTimes& t, double StageStats::*field) {
  return "{\"predict\":" + num(t.predict.*field) + ",\"raycast\":" + num(t.raycast.*field) +
         ",\"score\":" + num(t.score.*field) + ",\"resample\":" + num(t.resample.*field) +
         ",\"estimate\":" + num(t.estimate.*field) + ",\"total\":" + num(t.total.*field) + "}";
}

std::string size_text(const ConfigResult& r) {
  return std::to_string(r.size.width) + "x" + std::to_string(r.size.height);
}

}  // namespace

std::string json_line(const ConfigResult& r) {
  std::string s = "{";
  s += "\"map\":" + json_string(r.map);
  s += ",\"triangles\":" + std::to_string(r.triangles);
  s += ",\"particles\":" + std::to_string(r.particles);
  s += ",\"width\":" + std::to_string(r.size.width);
  s += ",\"height\":" + std::to_string(r.size.height);
  s += ",\"threads\":" + std::to_string(r.threads);
  s += ",\"spread\":" + json_string(to_string(r.spread));
  s += ",\"repeats\":" + std::to_string(r.repeats);
  s += ",\"resampled\":" + std::to_string(r.resampled);
  s += ",\"valid_pixels\":" + std::to_string(r.valid_pixels);
  s += ",\"ms\":" + stage_object(r.ms, &StageStats::median);
  s += ",\"ms_min\":" + stage_object(r.ms, &StageStats::min);
  s += ",\"ms_max\":" + stage_object(r.ms, &StageStats::max);
  s += ",\"wall_ms\":" + num(r.wall_ms);
  s += ",\"cores_used\":" + num(r.cores_used);
  s += ",\"cpu_ms\":" + num(r.cpu_ms);
  s += ",\"mrays_per_s\":" + num(r.mrays_per_s);
  s += ",\"particles_at_10hz\":" + std::to_string(r.particles_at_10hz);
  s += ",\"max_rss_mb\":" + num(r.max_rss_mb);
  s += ",\"load1\":" + num(r.load1);
  s += ",\"ray_cast_mode\":" + json_string(r.ray_cast_mode);
  s += ",\"coherence\":" + tools::json_number(r.coherence, "%.9g");
  s += ",\"particle_packets\":" + json_string(to_string(r.particle_packets));
  s += ",\"particle_packets_used\":" + std::string(r.particle_packets_used ? "true" : "false");
  s += ",\"spread_ratio\":" + tools::json_number(r.spread_ratio, "%.9g");
  s += ",\"update_cpu_ms\":" + num(r.update_cpu_ms);
  s += ",\"particles_at_10hz_cpu\":" + std::to_string(r.particles_at_10hz_cpu);
  if (r.prototype.run) {
    const ConfigResult::Prototype& p = r.prototype;
    s += ",\"hit_fraction\":" + num(r.hit_fraction);
    s += ",\"prototype\":{\"packets_ms\":" + num(p.packets_ms) +
         ",\"single_ms\":" + num(p.single_ms) + ",\"packets_cpu_ms\":" + num(p.packets_cpu_ms) +
         ",\"single_cpu_ms\":" + num(p.single_cpu_ms) +
         ",\"packets_mrays_per_s\":" + num(p.packets_mrays_per_s) +
         ",\"single_mrays_per_s\":" + num(p.single_mrays_per_s) +
         ",\"best_mrays_per_s\":" + num(p.best_mrays_per_s) + ",\"speedup\":" + num(p.speedup) +
         ",\"speedup_cpu\":" + num(p.speedup_cpu) + "}";
  }
  return s + "}";
}

// The prototype's columns, or dashes when it was not run.
std::string prototype_cells(const ConfigResult& r, const char* fmt, const char* none) {
  if (!r.prototype.run) return none;
  return format(fmt, r.prototype.best_mrays_per_s, r.prototype.speedup, r.prototype.speedup_cpu,
                r.hit_fraction);
}

std::string table_header() {
  return format(
             "%-14s %7s %6s %6s %3s %-10s %8s %9s %7s %8s %8s %9s %8s %9s %9s %5s %7s %7s %5s "
             "%5s %5s",
             "map", "tris", "N", "WxH", "thr", "spread", "predict", "raycast", "score", "resample",
             "estimate", "total", "Mrays/s", "N@10Hz", "N@10Hz/c", "cores", "rss MB", "proto", "x",
             "x/c", "hit") +
         "\n" + std::string(173, '-');
}

std::string table_row(const ConfigResult& r) {
  return format(
             "%-14.14s %7zu %6d %6s %3d %-10s %8.3f %9.3f %7.3f %8.3f %8.3f %9.3f %8.2f %9lld "
             "%9lld %5.2f %7.1f ",
             r.map_name.c_str(), r.triangles, r.particles, size_text(r).c_str(), r.threads,
             to_string(r.spread), r.ms.predict.median, r.ms.raycast.median, r.ms.score.median,
             r.ms.resample.median, r.ms.estimate.median, r.ms.total.median, r.mrays_per_s,
             r.particles_at_10hz, r.particles_at_10hz_cpu, r.cores_used, r.max_rss_mb) +
         prototype_cells(r, "%7.2f %5.2f %5.2f %5.3f", "      -     -     -     -");
}

std::string markdown_header() {
  return "| map | triangles | N | W×H | threads | spread | predict | raycast | score | resample | "
         "estimate | total (ms) | Mrays/s | N @ 10 Hz | N @ 10 Hz (CPU) | cores used | "
         "prototype Mrays/s | raymcl / prototype | (CPU) | hit fraction |\n"
         "|---|--:|--:|--:|--:|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|";
}

std::string markdown_row(const ConfigResult& r) {
  return format(
             "| %s | %zu | %d | %s | %d | %s | %.2f | %.2f | %.3f | %.2f | %.2f | %.2f | %.1f | "
             "%lld | %lld | %.2f | ",
             r.map_name.c_str(), r.triangles, r.particles, size_text(r).c_str(), r.threads,
             to_string(r.spread), r.ms.predict.median, r.ms.raycast.median, r.ms.score.median,
             r.ms.resample.median, r.ms.estimate.median, r.ms.total.median, r.mrays_per_s,
             r.particles_at_10hz, r.particles_at_10hz_cpu, r.cores_used) +
         prototype_cells(r, "%.1f | %.2f | %.2f | %.3f |", "- | - | - | - |");
}

}  // namespace raymcl::bench
