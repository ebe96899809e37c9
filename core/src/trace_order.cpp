#include "raymcl/trace_order.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace raymcl {
namespace {

/// Interleaves the low 14 bits of v with zeros (one axis of a 2D Morton code).
std::uint32_t spread_bits(std::uint32_t v) {
  v &= 0x3fff;
  v = (v | (v << 8)) & 0x00ff00ff;
  v = (v | (v << 4)) & 0x0f0f0f0f;
  v = (v | (v << 2)) & 0x33333333;
  v = (v | (v << 1)) & 0x55555555;
  return v;
}

/// Side (m) of the cells particles are grouped by for tracing.
constexpr double kTraceCell = 2.0;
/// A cloud spanning at most this (m) in x and y is traced in index order.
constexpr double kCompactCloud = 4.0 * kTraceCell;

}  // namespace

void coherent_trace_order(const std::vector<Particle>& particles,
                          const Eigen::Vector3d& view_axis_body, std::vector<std::uint64_t>& order,
                          std::vector<std::uint64_t>& scratch) {
  const std::size_t n = particles.size();
  order.resize(n);
  double lo_x = std::numeric_limits<double>::infinity(), lo_y = lo_x, hi_x = -lo_x, hi_y = -lo_x;
  for (const Particle& p : particles) {
    const Eigen::Vector3d t = p.T_map_body.translation();
    lo_x = std::min(lo_x, t.x()), hi_x = std::max(hi_x, t.x());
    lo_y = std::min(lo_y, t.y()), hi_y = std::max(hi_y, t.y());
  }
  const bool compact =
      !(hi_x - lo_x > kCompactCloud || hi_y - lo_y > kCompactCloud);  // NaN: compact
  for (std::size_t i = 0; i < n; ++i) {
    std::uint64_t key = 0;
    if (!compact) {
      const Eigen::Vector3d t = particles[i].T_map_body.translation();
      const Eigen::Vector3d f = particles[i].T_map_body.linear() * view_axis_body;
      const auto cell = [](double v, double lo) {
        return static_cast<std::uint32_t>(std::clamp((v - lo) / kTraceCell, 0.0, 16383.0));
      };
      const std::uint32_t octant =
          (f.x() < 0.0) << 2 | (f.y() < 0.0) << 1 | (std::abs(f.x()) < std::abs(f.y()));
      key = (spread_bits(cell(t.x(), lo_x)) | spread_bits(cell(t.y(), lo_y)) << 1) << 3 | octant;
    }
    order[i] = key << 32 | i;
  }
  if (compact) return;
  // Stable LSD radix sort on the 31 key bits, 8 at a time: O(n), ties stay in index order.
  scratch.resize(n);
  for (int shift = 32; shift < 64; shift += 8) {
    std::size_t start[257] = {};
    for (const std::uint64_t e : order) ++start[((e >> shift) & 0xff) + 1];
    for (int b = 0; b < 256; ++b) start[b + 1] += start[b];
    for (const std::uint64_t e : order) scratch[start[(e >> shift) & 0xff]++] = e;
    order.swap(scratch);
  }
}

}  // namespace raymcl
