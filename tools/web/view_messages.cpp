#include "view_messages.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "json_text.hpp"
#include "text_format.hpp"

namespace raymcl::web {

namespace {

using tools::format;
using tools::json_number;
using tools::json_string;

/// Little-endian binary message under construction.
class BinaryWriter {
 public:
  explicit BinaryWriter(BinaryKind kind, std::size_t reserve = 0) {
    bytes_.reserve(reserve + 4);
    bytes_.push_back(static_cast<char>(kind));
    bytes_.append(3, '\0');  // keeps the fields after the tag 4-byte aligned
  }
  template <class T>
  void put(T value) {
    char raw[sizeof(T)];
    std::memcpy(raw, &value, sizeof(T));
    // The page reads little-endian; so is every machine this builds on, but say so.
    static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "binary messages are little-endian");
    bytes_.append(raw, sizeof(T));
  }
  void f32(double v) { put(static_cast<float>(v)); }
  void f64(double v) { put(v); }
  void u32(std::uint32_t v) { put(v); }
  void u16(std::uint16_t v) { put(v); }
  void u8(std::uint8_t v) { put(v); }
  std::string take() { return std::move(bytes_); }

 private:
  std::string bytes_;
};

/// Millimetres of a depth for the page: 0 for no return / no hit, else 1..65534.
std::uint16_t to_mm(float depth_m) {
  if (!std::isfinite(depth_m) || depth_m <= 0.0f) return 0;
  return static_cast<std::uint16_t>(std::clamp(std::lround(depth_m * 1000.0f), 1L, 65534L));
}

std::string n3(double x) { return json_number(x, "%.3f"); }
std::string n6(double x) { return json_number(x, "%.6g"); }

}  // namespace

std::string printable_ascii(const std::string& s, std::size_t max_bytes) {
  std::string out;
  out.reserve(std::min(s.size(), max_bytes));
  for (std::size_t i = 0; i < s.size() && i < max_bytes; ++i)
    out += (s[i] >= ' ' && s[i] < 127) ? s[i] : '?';
  return out;
}

std::string estimate_json(const EstimateSample& e) {
  const Eigen::Vector3d p = e.T_map_body.translation();
  return "{\"type\":\"estimate\",\"t\":" + json_number(e.utime * 1e-6, "%.6f") +
         ",\"f\":" + std::to_string(e.frame_index) + ",\"x\":" + n3(p.x()) + ",\"y\":" + n3(p.y()) +
         ",\"z\":" + n3(p.z()) + ",\"yaw\":" + json_number(e.heading, "%.4f") +
         ",\"cxx\":" + n6(e.cov_xx) + ",\"cxy\":" + n6(e.cov_xy) + ",\"cyy\":" + n6(e.cov_yy) +
         ",\"vyaw\":" + n6(e.var_yaw) + ",\"st\":" + std::to_string(e.status) +
         ",\"n\":" + std::to_string(e.particles) + ",\"ess\":" + n6(e.ess) +
         ",\"mass\":" + n3(e.cluster_mass) + ",\"cl\":" + std::to_string(e.clusters) +
         ",\"ll\":" + n6(e.log_likelihood) + ",\"vp\":" + std::to_string(e.valid_pixels) +
         ",\"ms\":" + n3(e.step_ms) + ",\"lat\":" + n3(e.latency_ms) + "}";
}

std::string status_json(const raymcl::status_t& s) {
  std::string reasons = "[";
  const std::size_t n = std::min<std::size_t>({static_cast<std::size_t>(std::max(0, s.n_reasons)),
                                               s.reason.size(), s.reason_count.size(), 64});
  for (std::size_t i = 0; i < n; ++i) {
    if (i) reasons += ',';
    reasons += '[';
    reasons += json_string(printable_ascii(s.reason[i], 64));
    reasons += ',';
    reasons += std::to_string(s.reason_count[i]);
    reasons += ']';
  }
  reasons += "]";
  return "{\"type\":\"status\",\"t\":" + json_number(s.utime * 1e-6, "%.6f") +
         ",\"uptime\":" + n3(s.uptime_s) + ",\"received\":" + std::to_string(s.frames_received) +
         ",\"processed\":" + std::to_string(s.frames_processed) +
         ",\"dropped\":" + std::to_string(s.frames_dropped) +
         ",\"rejected\":" + std::to_string(s.frames_rejected) +
         ",\"odometry_received\":" + std::to_string(s.odometry_received) +
         ",\"odometry_rejected\":" + std::to_string(s.odometry_rejected) +
         ",\"init_received\":" + std::to_string(s.init_received) +
         ",\"init_rejected\":" + std::to_string(s.init_rejected) +
         ",\"undecodable\":" + std::to_string(s.messages_undecodable) + ",\"reasons\":" + reasons +
         ",\"last_error\":" + json_string(printable_ascii(s.last_error)) +
         ",\"filter_status\":" + std::to_string(s.filter_status) +
         ",\"particles\":" + std::to_string(s.particle_count) + "}";
}

TrajectoryPoint trajectory_point(const EstimateSample& e) {
  return {e.utime * 1e-6, e.T_map_body.translation().x(), e.T_map_body.translation().y()};
}

PlotSample plot_sample(const EstimateSample& e) {
  return {e.utime * 1e-6, e.log_likelihood, e.particles, e.latency_ms, e.step_ms, e.status};
}

std::string history_json(const std::vector<TrajectoryPoint>& trajectory,
                         const std::vector<PlotSample>& samples) {
  std::string out = "{\"type\":\"history\",\"trajectory\":[";
  out.reserve(32 + trajectory.size() * 28 + samples.size() * 48);
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const TrajectoryPoint& p = trajectory[i];
    if (i) out += ',';
    out += format("[%.3f,%s,%s]", p.t_s, n3(p.x).c_str(), n3(p.y).c_str());
  }
  out += "],\"samples\":[";
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const PlotSample& s = samples[i];
    if (i) out += ',';
    out += format("[%.3f,%s,%d,%s,%s,%d]", s.t_s, n6(s.log_likelihood).c_str(), s.particles,
                  n3(s.latency_ms).c_str(), n3(s.step_ms).c_str(), s.status);
  }
  return out + "]}";
}

std::string particles_binary(const raymcl::particles_t& p, int max_particles) {
  // The wire guard checked the arrays hold n elements; take the shortest anyway.
  const std::size_t n = std::min({static_cast<std::size_t>(std::max(0, p.n)), p.x.size(),
                                  p.y.size(), p.yaw.size(), p.weight.size()});
  const std::size_t keep = std::min(n, static_cast<std::size_t>(std::max(1, max_particles)));
  std::vector<std::size_t> chosen;
  chosen.reserve(keep);
  for (std::size_t k = 0; k < keep; ++k) {
    // An even subsample: particle k·n/keep (resampled clouds are in no spatial order).
    const std::size_t i = k * n / keep;
    if (std::isfinite(p.x[i]) && std::isfinite(p.y[i]) && std::isfinite(p.yaw[i]) &&
        std::isfinite(p.weight[i]) && std::abs(p.x[i]) < 1e6f && std::abs(p.y[i]) < 1e6f)
      chosen.push_back(i);
  }
  BinaryWriter w(BinaryKind::kParticles, 16 + chosen.size() * 16);
  w.f64(p.utime * 1e-6);
  w.u32(static_cast<std::uint32_t>(std::max(0, p.total_particles)));
  w.u32(static_cast<std::uint32_t>(chosen.size()));
  for (const std::size_t i : chosen) {
    w.f32(p.x[i]);
    w.f32(p.y[i]);
    w.f32(p.yaw[i]);
    w.f32(p.weight[i]);
  }
  return w.take();
}

std::string depth_binary(const DepthPair& pair, double d_min, double d_max) {
  const std::size_t n = static_cast<std::size_t>(pair.width) * pair.height;
  const bool simulated = pair.simulated_m.size() == n;
  BinaryWriter w(BinaryKind::kDepth, 24 + 4 * n);
  w.f64(pair.utime * 1e-6);
  w.u16(static_cast<std::uint16_t>(pair.width));
  w.u16(static_cast<std::uint16_t>(pair.height));
  w.f32(d_min);
  w.f32(d_max);
  w.u32(simulated ? 1u : 0u);
  for (std::size_t i = 0; i < n; ++i)
    w.u16(i < pair.measured_m.size() ? to_mm(pair.measured_m[i]) : 0);
  if (simulated)
    for (std::size_t i = 0; i < n; ++i) w.u16(to_mm(pair.simulated_m[i]));
  return w.take();
}

std::string map_binary(const std::vector<tools::Segment2>& segments, double height) {
  BinaryWriter w(BinaryKind::kMap, 8 + segments.size() * 16);
  w.f32(height);
  w.u32(static_cast<std::uint32_t>(segments.size()));
  for (const tools::Segment2& s : segments) {
    w.f32(s.a.x());
    w.f32(s.a.y());
    w.f32(s.b.x());
    w.f32(s.b.y());
  }
  return w.take();
}

std::string free_space_binary(const FreeSpace& free_space) {
  const double cell = free_space.options().cell_size;
  double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;
  if (!free_space.empty()) {
    x0 = x1 = free_space.cells().front().x;
    y0 = y1 = free_space.cells().front().y;
    for (const FreeCell& c : free_space.cells()) {
      x0 = std::min(x0, c.x), x1 = std::max(x1, c.x);
      y0 = std::min(y0, c.y), y1 = std::max(y1, c.y);
    }
  }
  const auto w =
      free_space.empty() ? 0u : static_cast<std::uint32_t>(std::lround((x1 - x0) / cell)) + 1;
  const auto h =
      free_space.empty() ? 0u : static_cast<std::uint32_t>(std::lround((y1 - y0) / cell)) + 1;
  std::string grid(static_cast<std::size_t>(w) * h, '\0');
  for (const FreeCell& c : free_space.cells()) {
    const auto i = static_cast<std::size_t>(std::lround((c.x - x0) / cell));
    const auto j = static_cast<std::size_t>(std::lround((c.y - y0) / cell));
    grid[j * w + i] = 1;
  }
  BinaryWriter out(BinaryKind::kFreeSpace, 20 + grid.size());
  out.f32(x0);
  out.f32(y0);
  out.f32(cell);
  out.u32(w);
  out.u32(h);
  std::string bytes = out.take();
  return bytes + grid;
}

std::string reply_json(const std::string& type, bool ok, const std::string& message) {
  return "{\"type\":" + json_string(type) + ",\"ok\":" + (ok ? "true" : "false") +
         ",\"message\":" + json_string(printable_ascii(message)) + "}";
}

}  // namespace raymcl::web
