#include "raymcl/trace_order.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "raymcl/detail/morton.hpp"
#include "raymcl/pose.hpp"

namespace raymcl {
namespace {

using detail::spread_bits_2d;
using detail::spread_bits_3d;

/// Side (m) of the cells particles are grouped by for tracing.
constexpr double kTraceCell = 2.0;
/// A cloud spanning at most this (m) in x and y is traced in index order.
constexpr double kCompactCloud = 4.0 * kTraceCell;

/// Metres per radian of heading in block_trace_order: a typical indoor depth (3 m), at which a
/// heading difference moves a ray's hit as far as the same difference in position.
constexpr double kHeadingScale = 3.0;

/// Stable LSD radix sort of (key << 32 | index) entries on the 32 key bits, 8 at a time.
void radix_sort_keys(std::vector<std::uint64_t>& order, std::vector<std::uint64_t>& scratch) {
  scratch.resize(order.size());
  for (int shift = 32; shift < 64; shift += 8) {
    std::size_t start[257] = {};
    for (const std::uint64_t e : order) ++start[((e >> shift) & 0xff) + 1];
    for (int b = 0; b < 256; ++b) start[b + 1] += start[b];
    for (const std::uint64_t e : order) scratch[start[(e >> shift) & 0xff]++] = e;
    order.swap(scratch);
  }
}

}  // namespace

void block_trace_order(const std::vector<Particle>& particles,
                       const Eigen::Vector3d& view_axis_body, std::vector<std::uint64_t>& order,
                       std::vector<std::uint64_t>& scratch) {
  const std::size_t n = particles.size();
  order.resize(n);
  if (n == 0) return;
  // Headings relative to the cloud's mean heading (of the unit vectors), wrapped to (−π, π], so
  // that a cloud around ±π is not cut in two; kept as float bits in the key half of `order`
  // until the keys are made.
  const auto heading_of = [&view_axis_body](const Particle& p) {
    return heading_of_axis(p.T_map_body, view_axis_body);
  };
  double sum_cos = 0.0, sum_sin = 0.0;
  for (const Particle& p : particles) {
    const double psi = heading_of(p);
    sum_cos += std::cos(psi), sum_sin += std::sin(psi);
  }
  const double heading0 = std::atan2(sum_sin, sum_cos);
  double lo[3], hi[3];
  for (int a = 0; a < 3; ++a) lo[a] = std::numeric_limits<double>::infinity(), hi[a] = -lo[a];
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d t = particles[i].T_map_body.translation();
    const auto heading =
        static_cast<float>(std::remainder(heading_of(particles[i]) - heading0, 2.0 * M_PI));
    std::uint32_t bits;
    std::memcpy(&bits, &heading, sizeof bits);
    order[i] = static_cast<std::uint64_t>(bits) << 32 | i;
    const double v[3] = {t.x(), t.y(), kHeadingScale * heading};
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], v[a]), hi[a] = std::max(hi[a], v[a]);
  }
  // One cell size (m) for the three axes, the largest range over 1023 cells.
  const double step = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]}) / 1023.0;
  const auto cell = [&](double v, int a) -> std::uint32_t {
    if (!(step > 0.0) || !(v == v)) return 0;  // All particles alike, or NaN.
    return static_cast<std::uint32_t>(std::clamp((v - lo[a]) / step, 0.0, 1023.0));
  };
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d t = particles[i].T_map_body.translation();
    const auto bits = static_cast<std::uint32_t>(order[i] >> 32);
    float heading;
    std::memcpy(&heading, &bits, sizeof heading);
    const std::uint64_t key = spread_bits_3d(cell(t.x(), 0)) | spread_bits_3d(cell(t.y(), 1)) << 1 |
                              spread_bits_3d(cell(kHeadingScale * heading, 2)) << 2;
    order[i] = key << 32 | i;
  }
  radix_sort_keys(order, scratch);
}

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
      key = (spread_bits_2d(cell(t.x(), lo_x)) | spread_bits_2d(cell(t.y(), lo_y)) << 1) << 3 |
            octant;
    }
    order[i] = key << 32 | i;
  }
  if (compact) return;
  // Stable radix sort on the 31 key bits: O(n), ties stay in index order.
  radix_sort_keys(order, scratch);
}

}  // namespace raymcl
