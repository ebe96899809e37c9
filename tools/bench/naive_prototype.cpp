#include "naive_prototype.hpp"

#include <algorithm>
#include <limits>

#include "raymcl/detail/embree_packet.hpp"
#include "raymcl/parallel.hpp"

namespace raymcl::bench {

const char* to_string(PrototypeMode mode) {
  return mode == PrototypeMode::kPackets ? "packets" : "single";
}

NaivePrototype::NaivePrototype(const Map& map, std::vector<Eigen::Vector3f> rays_cam,
                               float max_range, PrototypeMode mode)
    : map_(map),
      rays_cam_(std::move(rays_cam)),
      max_range_(max_range),
      mode_(mode),
      packet_width_(detail::choose_packet_width(map.device(), 0)) {}

void NaivePrototype::cast(const std::vector<Pose3d>& T_map_cam, std::vector<float>& depth) const {
  const std::size_t n = rays_cam_.size();
  depth.resize(T_map_cam.size() * n);
  parallel_for(T_map_cam.size(), 1, [&](std::size_t begin, std::size_t end) {
    const FlushDenormalsScope flush_denormals;
    for (std::size_t i = begin; i < end; ++i) {
      float* out = depth.data() + i * n;
      if (mode_ == PrototypeMode::kSingleRays) {
        cast_single(T_map_cam[i], out);
      } else if (packet_width_ == 16) {
        cast_packets<16>(T_map_cam[i], out);
      } else if (packet_width_ == 8) {
        cast_packets<8>(T_map_cam[i], out);
      } else {
        cast_packets<4>(T_map_cam[i], out);
      }
    }
  });
}

template <int K>
void NaivePrototype::cast_packets(const Pose3d& T_map_cam, float* depth) const {
  const Eigen::Matrix3f R = T_map_cam.linear().cast<float>();
  const Eigen::Vector3f o = T_map_cam.translation().cast<float>();
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  alignas(64) typename detail::EmbreePacket<K>::RayHit rh;
  alignas(64) int valid[K];
  const std::size_t n = rays_cam_.size();
  for (std::size_t base = 0; base < n; base += K) {
    for (int k = 0; k < K; ++k) {
      const std::size_t j = std::min(base + k, n - 1);  // Padding lanes repeat the last ray.
      valid[k] = base + k < n ? -1 : 0;
      const Eigen::Vector3f d = R * rays_cam_[j];
      rh.ray.org_x[k] = o.x();
      rh.ray.org_y[k] = o.y();
      rh.ray.org_z[k] = o.z();
      rh.ray.dir_x[k] = d.x();
      rh.ray.dir_y[k] = d.y();
      rh.ray.dir_z[k] = d.z();
      rh.ray.tnear[k] = 0.f;
      rh.ray.tfar[k] = max_range_;
      rh.ray.time[k] = 0.f;
      rh.ray.mask[k] = static_cast<unsigned>(-1);
      rh.ray.id[k] = static_cast<unsigned>(k);
      rh.ray.flags[k] = 0;
      rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
    }
    detail::EmbreePacket<K>::intersect(valid, map_.scene(), &context, &rh);
    for (int k = 0; k < K && base + k < n; ++k)
      depth[base + k] = rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID
                            ? rh.ray.tfar[k]
                            : std::numeric_limits<float>::infinity();
  }
}

void NaivePrototype::cast_single(const Pose3d& T_map_cam, float* depth) const {
  const Eigen::Matrix3f R = T_map_cam.linear().cast<float>();
  const Eigen::Vector3f o = T_map_cam.translation().cast<float>();
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  for (std::size_t j = 0; j < rays_cam_.size(); ++j) {
    const Eigen::Vector3f d = R * rays_cam_[j];
    RTCRayHit rh;
    rh.ray.org_x = o.x();
    rh.ray.org_y = o.y();
    rh.ray.org_z = o.z();
    rh.ray.dir_x = d.x();
    rh.ray.dir_y = d.y();
    rh.ray.dir_z = d.z();
    rh.ray.tnear = 0.f;
    rh.ray.tfar = max_range_;
    rh.ray.time = 0.f;
    rh.ray.mask = static_cast<unsigned>(-1);
    rh.ray.id = 0;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(map_.scene(), &context, &rh);
    depth[j] = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID ? rh.ray.tfar
                                                        : std::numeric_limits<float>::infinity();
  }
}

}  // namespace raymcl::bench
