#pragma once
/// \file ray_caster.hpp
/// Simulated depth images from the map: a fixed set of camera rays cast from any pose, as Embree
/// ray packets over compact groups of neighbouring rays, or as single rays where the map is too
/// fine for packets to pay (docs/ray_casting.md).
#include <cstddef>
#include <vector>

#include "raymcl/map.hpp"
#include "raymcl/pose.hpp"

namespace raymcl {

/// How a RayCaster traces its ray groups.
enum class RayCastMode {
  kAuto,        ///< Packets, unless the map looks too fine for them from sample views (below).
  kPackets,     ///< rtcIntersect{4,8,16}, one packet per group, coherent context.
  kSingleRays,  ///< rtcIntersect1 per ray, group after group.
};

const char* to_string(RayCastMode mode);

struct RayCasterOptions {
  float max_range = 8.0f;  ///< Rays are traced to this optical depth (m); misses report +infinity.
  float min_range = 0.0f;  ///< tnear (m): hits closer than this are ignored.
  int packet_width = 0;    ///< 4, 8 or 16; 0 = choose from the CPU (16 on AVX-512, 8 on AVX2,
                           ///< else 4), capped at what the Embree build supports natively.
  RayCastMode mode = RayCastMode::kAuto;  ///< kAuto decides once, at construction, from views
                                          ///< of the map (RayCaster::coherence()).
};

/// Casts a fixed set of optical-frame rays (z component 1, so the hit parameter is optical depth)
/// from any camera pose. Stateless after construction; thread-safe.
///
/// The rays are traced in *groups* of up to packet_width() rays: consecutive rays of a Z-order
/// curve over their image-plane coordinates (compact tiles of the image), the last group padded.
/// A group is one packet in packet mode (docs/ray_casting.md §1).
class RayCaster {
 public:
  /// Preconditions (else std::invalid_argument): 0 <= min_range < max_range, packet_width in
  /// {0, 4, 8, 16}, every ray finite with z > 0. The map must outlive the caster.
  RayCaster(const Map& map, std::vector<Eigen::Vector3f> rays_cam,
            const RayCasterOptions& options = {});

  /// Optical depth of every ray from camera pose T_map_cam into depth[0 .. ray_count()),
  /// +infinity for a miss, in mode().
  void render(const Pose3d& T_map_cam, float* depth) const;
  /// Same as render() with single rays in input order (rtcIntersect1): the reference the packet
  /// path is tested against.
  void render_scalar(const Pose3d& T_map_cam, float* depth) const;
  /// Packets across poses (docs/ray_casting.md §3): the rays seen from `count` camera poses
  /// T_map_cam[0 .. count), 1 <= count <= packet_width(), with one packet per ray whose lanes are
  /// that ray from each pose (the lanes of the missing poses masked off). Pose k's depths go to
  /// depth[k · ray_count() .. (k + 1) · ray_count()), +infinity for a miss. Always packets,
  /// whatever mode(): nearby poses make nearly parallel lanes even where the map is fine.
  void render_across(const Pose3d* T_map_cam, int count, float* depth) const;

  std::size_t ray_count() const { return rays_cam_.size(); }
  int packet_width() const { return packet_width_; }
  RayCastMode mode() const { return mode_; }
  const RayCasterOptions& options() const { return options_; }

  std::size_t group_count() const { return group_count_; }
  /// Ray indices of group g: group_rays(g)[0 .. group_size(g)).
  const unsigned* group_rays(std::size_t g) const { return &group_rays_[g * packet_width_]; }
  int group_size(std::size_t g) const { return group_sizes_[g]; }

  /// Mean share of distinct triangles among the hits of one group, over the sample views kAuto
  /// decides from (1 = every ray of a group hits its own triangle); NaN when it was not measured
  /// (mode given, or no sample view saw anything).
  double coherence() const { return distinct_hit_share_; }

  /// Mean angular size (rad) of a ray group: the diagonal of the bounding box of its rays'
  /// x/z, y/z, over the groups of at least two rays (0 when there are none). How far apart the
  /// lanes of one image's packets are, to compare packets across poses with.
  double group_extent() const { return group_extent_; }

  /// Packet width this CPU supports best (16, 8 or 4).
  static int native_packet_width();

 private:
  /// The rays of groups[0 .. count) in mode(); the other entries of `depth` are left as they are.
  void trace(const Pose3d& T_map_cam, const unsigned* groups, std::size_t count,
             float* depth) const;
  template <int K>
  void trace_packets(const Pose3d& T_map_cam, const unsigned* groups, std::size_t count,
                     float* depth) const;
  template <int K>
  void trace_across(const Pose3d* T_map_cam, int count, float* depth) const;
  void trace_single(const Pose3d& T_map_cam, const unsigned* groups, std::size_t count,
                    float* depth, unsigned* prim_ids) const;
  double measure_distinct_hit_share() const;

  const Map& map_;
  std::vector<Eigen::Vector3f> rays_cam_;
  RayCasterOptions options_;
  int packet_width_ = 4;
  RayCastMode mode_ = RayCastMode::kPackets;
  double distinct_hit_share_;
  double group_extent_ = 0.0;
  std::size_t group_count_ = 0;
  // Group g occupies lanes [g·K, (g+1)·K) of these, K = packet_width_: the ray index of each
  // lane (padding lanes repeat the group's last ray and are masked off), the directions as
  // structure-of-arrays (x, y, z blocks of group_count_·K floats) and each lane's valid mask.
  std::vector<unsigned> group_rays_;
  std::vector<int> group_sizes_;
  std::vector<float> lane_dirs_;
  std::vector<int> lane_valid_;
  std::vector<unsigned> all_groups_;  ///< 0, 1, ..., group_count_ − 1.
};

}  // namespace raymcl
