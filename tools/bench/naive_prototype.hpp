#pragma once
/// \file naive_prototype.hpp
/// The reference raymcl-bench measures raymcl against: what a first Embree prototype of the
/// measurement model's ray casting would be. One parallel task per particle, the image's rays in
/// row-major order, either in packets of the CPU's native width (rtcIntersect4/8/16 with the
/// coherent-context flag Embree's documentation recommends for packets) or one rtcIntersect1 per
/// ray. No ray ordering, no particle ordering, no scoring: cast only. Kept deliberately plain.
#include <vector>

#include "raymcl/map.hpp"
#include "raymcl/pose.hpp"

namespace raymcl::bench {

enum class PrototypeMode {
  kPackets,     ///< rtcIntersect{4,8,16} over consecutive rays of a row-major image.
  kSingleRays,  ///< rtcIntersect1 per ray.
};

const char* to_string(PrototypeMode mode);

class NaivePrototype {
 public:
  /// rays_cam: optical-frame directions with z = 1 (their hit parameter is optical depth), in
  /// image row-major order. Rays are traced over (0, max_range]. The map must outlive this.
  NaivePrototype(const Map& map, std::vector<Eigen::Vector3f> rays_cam, float max_range,
                 PrototypeMode mode);

  /// Optical depth of every ray from every camera pose: depth[i·ray_count() + j] for pose i and
  /// ray j, +infinity for a miss. Resizes `depth`. Parallel over poses (one task each).
  void cast(const std::vector<Pose3d>& T_map_cam, std::vector<float>& depth) const;

  std::size_t ray_count() const { return rays_cam_.size(); }
  PrototypeMode mode() const { return mode_; }
  int packet_width() const { return packet_width_; }

 private:
  template <int K>
  void cast_packets(const Pose3d& T_map_cam, float* depth) const;
  void cast_single(const Pose3d& T_map_cam, float* depth) const;

  const Map& map_;
  std::vector<Eigen::Vector3f> rays_cam_;
  float max_range_;
  PrototypeMode mode_;
  int packet_width_;
};

}  // namespace raymcl::bench
