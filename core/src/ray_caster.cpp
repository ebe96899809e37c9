#include "raymcl/ray_caster.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "raymcl/detail/embree_packet.hpp"
#include "raymcl/detail/morton.hpp"
#include "raymcl/parallel.hpp"

namespace raymcl {

namespace {

template <int K>
using Packet = detail::EmbreePacket<K>;

constexpr unsigned kNoHit = std::numeric_limits<unsigned>::max();

/// Sample views kAuto measures coherence from, and at most this many groups of each.
constexpr int kSampleViews = 64;
constexpr std::size_t kSampleGroupsPerView = 512;
/// kAuto takes packets when fewer than this share of a group's hits are on distinct triangles
/// (docs/ray_casting.md §2): where neighbouring rays keep hitting their own triangles, a packet's
/// traversal is the union of its rays' paths and single rays are cheaper.
constexpr double kPacketDistinctHitShare = 0.5;

/// Trace order of the rays: along a Z-order curve over their image-plane coordinates, so each
/// group of K consecutive rays is a compact bundle (a 4×4 or 4×2 tile rather than a strip of a
/// row) whose lanes stay in the same BVH nodes for longer (docs/ray_casting.md §1). Large images
/// are left in input order: K neighbouring pixels of a row are already a narrow bundle, and the
/// sort would cost more than it saves.
std::vector<unsigned> coherent_order(const std::vector<Eigen::Vector3f>& rays) {
  constexpr std::size_t kMaxReordered = 1 << 16;
  std::vector<unsigned> order(rays.size());
  std::iota(order.begin(), order.end(), 0u);
  if (rays.size() < 2 || rays.size() > kMaxReordered) return order;
  // Quantise x/z, y/z onto the smallest non-zero step between consecutive rays: for a row-major
  // pixel grid that is the pixel pitch, so the grid maps onto consecutive integers.
  float min_x = std::numeric_limits<float>::infinity(), min_y = min_x, max_x = -min_x,
        max_y = -min_x;
  float step_x = min_x, step_y = min_x;
  std::vector<float> xs(rays.size()), ys(rays.size());
  for (std::size_t i = 0; i < rays.size(); ++i) {
    xs[i] = rays[i].x() / rays[i].z();
    ys[i] = rays[i].y() / rays[i].z();
    min_x = std::min(min_x, xs[i]), max_x = std::max(max_x, xs[i]);
    min_y = std::min(min_y, ys[i]), max_y = std::max(max_y, ys[i]);
    if (i > 0) {
      const float dx = std::abs(xs[i] - xs[i - 1]), dy = std::abs(ys[i] - ys[i - 1]);
      if (dx > 1e-7f) step_x = std::min(step_x, dx);
      if (dy > 1e-7f) step_y = std::min(step_y, dy);
    }
  }
  const auto quantise = [](float v, float lo, float hi, float step) -> std::uint32_t {
    if (!std::isfinite(step) || !(hi > lo)) return 0;
    const float cells = std::min(65535.f, std::round((hi - lo) / step));
    return static_cast<std::uint32_t>(
        std::clamp(std::round((v - lo) / (hi - lo) * cells), 0.f, 65535.f));
  };
  // Sort (Morton code, index) pairs packed in one integer: ties keep input order.
  std::vector<std::uint64_t> keyed(rays.size());
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const std::uint64_t code = detail::spread_bits_2d(quantise(xs[i], min_x, max_x, step_x)) |
                               (detail::spread_bits_2d(quantise(ys[i], min_y, max_y, step_y)) << 1);
    keyed[i] = (code << 32) | i;
  }
  std::sort(keyed.begin(), keyed.end());
  for (std::size_t i = 0; i < rays.size(); ++i)
    order[i] = static_cast<unsigned>(keyed[i] & 0xffffffffu);
  return order;
}

/// An intersect context flagged coherent: Embree's hint for packets of neighbouring rays.
RTCIntersectContext coherent_context() {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  return context;
}

}  // namespace

const char* to_string(RayCastMode mode) {
  switch (mode) {
    case RayCastMode::kAuto:
      return "auto";
    case RayCastMode::kPackets:
      return "packets";
    case RayCastMode::kSingleRays:
      return "single";
  }
  return "?";
}

int RayCaster::native_packet_width() {
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f")) return 16;
  if (__builtin_cpu_supports("avx2")) return 8;
  return 4;
}

RayCaster::RayCaster(const Map& map, std::vector<Eigen::Vector3f> rays_cam,
                     const RayCasterOptions& options)
    : map_(map),
      rays_cam_(std::move(rays_cam)),
      options_(options),
      distinct_hit_share_(std::numeric_limits<double>::quiet_NaN()) {
  if (!(options.min_range >= 0.f) || !(options.max_range > options.min_range))
    throw std::invalid_argument("RayCaster: need 0 <= min_range < max_range");
  if (options.packet_width != 0 && options.packet_width != 4 && options.packet_width != 8 &&
      options.packet_width != 16)
    throw std::invalid_argument("RayCaster: packet_width must be 0, 4, 8 or 16, got " +
                                std::to_string(options.packet_width));
  for (const auto& r : rays_cam_)
    if (!(r.z() > 0.f) || !r.allFinite())
      throw std::invalid_argument(
          "RayCaster: rays must be finite with positive z (optical depth parameter)");
  packet_width_ = detail::choose_packet_width(map.device(), options.packet_width);
  const auto K = static_cast<std::size_t>(packet_width_);

  // Groups: K consecutive rays of the Z-order (docs/ray_casting.md §1), the last one padded (its
  // padding lanes repeat its last ray and are masked off).
  const std::vector<unsigned> order = coherent_order(rays_cam_);
  for (std::size_t i = 0; i < order.size(); i += K) {
    const std::size_t end = std::min(order.size(), i + K);
    for (std::size_t k = 0; k < K; ++k) {
      group_rays_.push_back(order[std::min(i + k, end - 1)]);
      lane_valid_.push_back(i + k < end ? -1 : 0);
    }
    group_sizes_.push_back(static_cast<int>(end - i));
  }
  group_count_ = group_sizes_.size();
  all_groups_.resize(group_count_);
  std::iota(all_groups_.begin(), all_groups_.end(), 0u);
  const std::size_t lanes = group_rays_.size();
  lane_dirs_.resize(3 * lanes);
  for (std::size_t l = 0; l < lanes; ++l) {
    const Eigen::Vector3f& d = rays_cam_[group_rays_[l]];
    lane_dirs_[l] = d.x();
    lane_dirs_[lanes + l] = d.y();
    lane_dirs_[2 * lanes + l] = d.z();
  }

  double extent_sum = 0.0;
  int extent_groups = 0;
  for (std::size_t g = 0; g < group_count_; ++g) {
    if (group_sizes_[g] < 2) continue;
    Eigen::AlignedBox2f box;
    for (int k = 0; k < group_sizes_[g]; ++k) {
      const Eigen::Vector3f& d = rays_cam_[group_rays_[g * K + k]];
      box.extend(Eigen::Vector2f(d.x() / d.z(), d.y() / d.z()));
    }
    extent_sum += box.diagonal().norm();
    ++extent_groups;
  }
  group_extent_ = extent_groups > 0 ? extent_sum / extent_groups : 0.0;

  mode_ = options.mode;
  if (mode_ == RayCastMode::kAuto) {
    distinct_hit_share_ = measure_distinct_hit_share();
    mode_ = distinct_hit_share_ < kPacketDistinctHitShare || !std::isfinite(distinct_hit_share_)
                ? RayCastMode::kPackets
                : RayCastMode::kSingleRays;
  }
}

double RayCaster::measure_distinct_hit_share() const {
  // Views from a fixed pseudo-random set of points of the map's bounding box (its middle 80 % in
  // x, y and the middle 40 % in z: where a camera could be), looking level in random directions,
  // traced with single rays; counted: the distinct triangles among each group's hits. The same
  // map and rays always give the same share, so the choice is deterministic.
  if (group_count_ == 0) return std::numeric_limits<double>::quiet_NaN();
  const Eigen::AlignedBox3f box = map_.bounds();
  const Eigen::Vector3f lo = box.min(), size = box.sizes();
  std::uint64_t state = 0x9e3779b97f4a7c15ull;
  const auto uniform = [&state] {
    // splitmix64: a fixed stream, independent of the filter's random streams.
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  };
  const std::size_t stride = std::max<std::size_t>(1, group_count_ / kSampleGroupsPerView);
  std::vector<unsigned> sample_groups;
  for (std::size_t g = 0; g < group_count_; g += stride)
    sample_groups.push_back(static_cast<unsigned>(g));
  std::vector<float> depth(rays_cam_.size());
  std::vector<unsigned> prim(rays_cam_.size(), kNoHit);
  double share_sum = 0.0;
  long groups_with_hits = 0;
  std::vector<unsigned> hits;
  for (int v = 0; v < kSampleViews; ++v) {
    const Eigen::Vector3d origin(lo.x() + (0.1 + 0.8 * uniform()) * size.x(),
                                 lo.y() + (0.1 + 0.8 * uniform()) * size.y(),
                                 lo.z() + (0.3 + 0.4 * uniform()) * size.z());
    const double yaw = 2.0 * M_PI * uniform();
    // Optical frame looking level along (cos yaw, sin yaw, 0) of the map, image y down.
    Eigen::Matrix3d R;
    R.col(2) = Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0.0);
    R.col(1) = Eigen::Vector3d(0.0, 0.0, -1.0);
    R.col(0) = R.col(1).cross(R.col(2));
    Pose3d T = Pose3d::Identity();
    T.linear() = R;
    T.translation() = origin;
    trace_single(T, sample_groups.data(), sample_groups.size(), depth.data(), prim.data());
    for (const unsigned g : sample_groups) {
      hits.clear();
      for (int k = 0; k < group_sizes_[g]; ++k) {
        const unsigned id = prim[group_rays_[g * packet_width_ + k]];
        if (id != kNoHit) hits.push_back(id);
      }
      if (hits.size() < 2) continue;
      std::sort(hits.begin(), hits.end());
      const auto distinct = std::unique(hits.begin(), hits.end()) - hits.begin();
      share_sum += static_cast<double>(distinct - 1) / static_cast<double>(hits.size() - 1);
      ++groups_with_hits;
    }
  }
  return groups_with_hits > 0 ? share_sum / static_cast<double>(groups_with_hits)
                              : std::numeric_limits<double>::quiet_NaN();
}

void RayCaster::render(const Pose3d& T_map_cam, float* depth) const {
  trace(T_map_cam, all_groups_.data(), all_groups_.size(), depth);
}

void RayCaster::trace(const Pose3d& T_map_cam, const unsigned* groups, std::size_t count,
                      float* depth) const {
  if (count == 0) return;
  const FlushDenormalsScope flush_denormals;
  if (mode_ == RayCastMode::kSingleRays)
    return trace_single(T_map_cam, groups, count, depth, nullptr);
  switch (packet_width_) {
    case 16:
      trace_packets<16>(T_map_cam, groups, count, depth);
      break;
    case 8:
      trace_packets<8>(T_map_cam, groups, count, depth);
      break;
    default:
      trace_packets<4>(T_map_cam, groups, count, depth);
      break;
  }
}

template <int K>
void RayCaster::trace_packets(const Pose3d& T_map_cam, const unsigned* groups, std::size_t count,
                              float* depth) const {
  const Eigen::Matrix3f R = T_map_cam.linear().cast<float>();
  const Eigen::Vector3f o = T_map_cam.translation().cast<float>();
  const float inf = std::numeric_limits<float>::infinity();

  RTCIntersectContext context = coherent_context();

  // Embree writes only tfar and the hit fields, so origin, tnear, mask etc. are set once.
  alignas(64) typename Packet<K>::RayHit rh;
  alignas(64) int valid[K];
  detail::init_packet_lanes<K>(rh, o.x(), o.y(), o.z(), options_.min_range);

  const std::size_t lanes = group_rays_.size();
  const float* dx = lane_dirs_.data();
  const float* dy = dx + lanes;
  const float* dz = dy + lanes;
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t base = static_cast<std::size_t>(groups[i]) * K;
    for (int k = 0; k < K; ++k) {
      const float x = dx[base + k], y = dy[base + k], z = dz[base + k];
      rh.ray.dir_x[k] = R(0, 0) * x + R(0, 1) * y + R(0, 2) * z;
      rh.ray.dir_y[k] = R(1, 0) * x + R(1, 1) * y + R(1, 2) * z;
      rh.ray.dir_z[k] = R(2, 0) * x + R(2, 1) * y + R(2, 2) * z;
      rh.ray.tfar[k] = options_.max_range;
      rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
      valid[k] = lane_valid_[base + k];
    }
    Packet<K>::intersect(valid, map_.scene(), &context, &rh);
    const unsigned* rays = &group_rays_[base];
    const int size = group_sizes_[groups[i]];
    for (int k = 0; k < size; ++k)
      depth[rays[k]] = rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID ? rh.ray.tfar[k] : inf;
  }
}

void RayCaster::render_across(const Pose3d* T_map_cam, int count, float* depth) const {
  if (count < 1 || count > packet_width_)
    throw std::invalid_argument("RayCaster::render_across: need 1 <= count <= packet_width");
  const FlushDenormalsScope flush_denormals;
  switch (packet_width_) {
    case 16:
      trace_across<16>(T_map_cam, count, depth);
      break;
    case 8:
      trace_across<8>(T_map_cam, count, depth);
      break;
    default:
      trace_across<4>(T_map_cam, count, depth);
      break;
  }
}

template <int K>
void RayCaster::trace_across(const Pose3d* T_map_cam, int count, float* depth) const {
  const float inf = std::numeric_limits<float>::infinity();
  RTCIntersectContext context = coherent_context();

  // Lane k is pose k (padding lanes repeat pose 0 and are masked off): its origin is set once,
  // its rotation kept as structure-of-arrays so the per-ray direction loop vectorises.
  alignas(64) typename Packet<K>::RayHit rh;
  alignas(64) int valid[K];
  alignas(64) float r[9][K];
  detail::init_packet_lanes<K>(rh, 0.f, 0.f, 0.f, options_.min_range);
  for (int k = 0; k < K; ++k) {
    const Pose3d& T = T_map_cam[k < count ? k : 0];
    const Eigen::Matrix3f R = T.linear().cast<float>();
    const Eigen::Vector3f o = T.translation().cast<float>();
    rh.ray.org_x[k] = o.x();
    rh.ray.org_y[k] = o.y();
    rh.ray.org_z[k] = o.z();
    for (int i = 0; i < 9; ++i) r[i][k] = R(i / 3, i % 3);
    valid[k] = k < count ? -1 : 0;
  }

  // Rays in the Z-order of the groups, so consecutive packets stay in the same BVH nodes.
  const std::size_t lanes = group_rays_.size();
  const std::size_t rays = rays_cam_.size();
  const float* dx = lane_dirs_.data();
  const float* dy = dx + lanes;
  const float* dz = dy + lanes;
  for (std::size_t g = 0; g < group_count_; ++g) {
    const std::size_t base = g * static_cast<std::size_t>(packet_width_);
    for (int j = 0; j < group_sizes_[g]; ++j) {
      const float x = dx[base + j], y = dy[base + j], z = dz[base + j];
      for (int k = 0; k < K; ++k) {
        // The same expression as the single-pose paths, per lane.
        rh.ray.dir_x[k] = r[0][k] * x + r[1][k] * y + r[2][k] * z;
        rh.ray.dir_y[k] = r[3][k] * x + r[4][k] * y + r[5][k] * z;
        rh.ray.dir_z[k] = r[6][k] * x + r[7][k] * y + r[8][k] * z;
        rh.ray.tfar[k] = options_.max_range;
        rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
      }
      Packet<K>::intersect(valid, map_.scene(), &context, &rh);
      const unsigned ray = group_rays_[base + j];
      for (int k = 0; k < count; ++k)
        depth[k * rays + ray] = rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID ? rh.ray.tfar[k] : inf;
    }
  }
}

void RayCaster::trace_single(const Pose3d& T_map_cam, const unsigned* groups, std::size_t count,
                             float* depth, unsigned* prim_ids) const {
  const Eigen::Matrix3f R = T_map_cam.linear().cast<float>();
  const Eigen::Vector3f o = T_map_cam.translation().cast<float>();
  const float inf = std::numeric_limits<float>::infinity();
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  const std::size_t lanes = group_rays_.size();
  const float* dx = lane_dirs_.data();
  const float* dy = dx + lanes;
  const float* dz = dy + lanes;
  RTCRayHit rh;
  rh.ray.org_x = o.x();
  rh.ray.org_y = o.y();
  rh.ray.org_z = o.z();
  rh.ray.time = 0.f;
  rh.ray.mask = static_cast<unsigned>(-1);
  rh.ray.id = 0;
  rh.ray.flags = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t base = static_cast<std::size_t>(groups[i]) * packet_width_;
    const int size = group_sizes_[groups[i]];
    for (int k = 0; k < size; ++k) {
      const float x = dx[base + k], y = dy[base + k], z = dz[base + k];
      // The same expression as the packet lanes, so both modes cast identical directions.
      rh.ray.dir_x = R(0, 0) * x + R(0, 1) * y + R(0, 2) * z;
      rh.ray.dir_y = R(1, 0) * x + R(1, 1) * y + R(1, 2) * z;
      rh.ray.dir_z = R(2, 0) * x + R(2, 1) * y + R(2, 2) * z;
      rh.ray.tnear = options_.min_range;
      rh.ray.tfar = options_.max_range;
      rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
      rtcIntersect1(map_.scene(), &context, &rh);
      const bool hit = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
      const unsigned ray = group_rays_[base + k];
      depth[ray] = hit ? rh.ray.tfar : inf;
      if (prim_ids) prim_ids[ray] = hit ? rh.hit.primID : kNoHit;
    }
  }
}

void RayCaster::render_scalar(const Pose3d& T_map_cam, float* depth) const {
  const FlushDenormalsScope flush_denormals;
  const Eigen::Matrix3f R = T_map_cam.linear().cast<float>();
  const Eigen::Vector3f o = T_map_cam.translation().cast<float>();
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  for (std::size_t i = 0; i < rays_cam_.size(); ++i) {
    const Eigen::Vector3f d = R * rays_cam_[i];
    RTCRayHit rh;
    rh.ray.org_x = o.x();
    rh.ray.org_y = o.y();
    rh.ray.org_z = o.z();
    rh.ray.tnear = options_.min_range;
    rh.ray.dir_x = d.x();
    rh.ray.dir_y = d.y();
    rh.ray.dir_z = d.z();
    rh.ray.time = 0.f;
    rh.ray.tfar = options_.max_range;
    rh.ray.mask = static_cast<unsigned>(-1);
    rh.ray.id = static_cast<unsigned>(i);
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(map_.scene(), &context, &rh);
    depth[i] = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID ? rh.ray.tfar
                                                        : std::numeric_limits<float>::infinity();
  }
}

}  // namespace raymcl
