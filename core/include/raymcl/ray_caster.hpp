#pragma once
/// \file ray_caster.hpp
/// Simulated depth images from the map: Embree ray packets, one packet group per particle.
#include <vector>

#include "raymcl/map.hpp"
#include "raymcl/pose.hpp"

namespace raymcl {

struct RayCasterOptions {
  float max_range = 8.0f;   ///< Rays are traced to this optical depth (m); misses report +infinity.
  float min_range = 0.0f;   ///< tnear (m): hits closer than this are ignored.
  int packet_width = 0;     ///< 4, 8 or 16; 0 = choose from the CPU (16 on AVX-512, 8 on AVX2, else 4),
                            ///< capped at what the Embree build supports natively.
};

/// Casts a fixed set of optical-frame rays (z component 1, so the hit parameter is optical depth)
/// from any camera pose. Stateless after construction; thread-safe. Internally the rays are
/// traced in a Z-order (compact 4×4-ish bundles per packet) and written back in input order.
class RayCaster {
 public:
  /// Preconditions (else std::invalid_argument): 0 <= min_range < max_range, packet_width in
  /// {0, 4, 8, 16}, every ray finite with z > 0. The map must outlive the caster.
  RayCaster(const Map& map, std::vector<Eigen::Vector3f> rays_cam, const RayCasterOptions& options = {});

  /// Optical depth of every ray from camera pose T_map_cam into depth[0 .. ray_count()),
  /// +infinity for a miss, using ray packets of packet_width().
  void render(const Pose3d& T_map_cam, float* depth) const;
  /// Same with single rays (rtcIntersect1): the reference the packet path is tested against.
  void render_scalar(const Pose3d& T_map_cam, float* depth) const;

  std::size_t ray_count() const { return rays_cam_.size(); }
  int packet_width() const { return packet_width_; }
  const RayCasterOptions& options() const { return options_; }

  /// Packet width this CPU supports best (16, 8 or 4).
  static int native_packet_width();

 private:
  template <int K>
  void render_packets(const Pose3d& T_map_cam, float* depth) const;

  const Map& map_;
  std::vector<Eigen::Vector3f> rays_cam_;
  RayCasterOptions options_;
  int packet_width_ = 4;
  // Precomputed for the packet loop: ray directions as structure-of-arrays (x, y, z blocks),
  // in packet order (ray index packet_order_[k] is traced in lane k), padded to a multiple of 16.
  std::vector<float> packet_dirs_;
  std::vector<unsigned> packet_order_;
  std::size_t padded_count_ = 0;
};

}  // namespace raymcl
