#pragma once
/// \file map.hpp
/// The building model as an Embree scene, ready for ray casting.
#include <embree3/rtcore.h>

#include <memory>
#include <mutex>
#include <string>

#include "raymcl/triangle_mesh.hpp"

namespace raymcl {

/// Owns an Embree device and a committed, high-quality static scene of one triangle geometry.
/// Immutable after construction and safe to trace from many threads.
class Map {
 public:
  /// Builds the scene. Precondition: the mesh has at least one triangle (else
  /// std::invalid_argument).
  explicit Map(TriangleMesh mesh);
  ~Map();
  Map(const Map&) = delete;
  Map& operator=(const Map&) = delete;

  RTCScene scene() const { return scene_; }
  RTCDevice device() const { return device_; }
  const TriangleMesh& mesh() const { return mesh_; }
  std::size_t triangle_count() const { return mesh_.triangles.size(); }
  Eigen::AlignedBox3f bounds() const { return bounds_; }

  /// Distance along a single ray to the first hit, or +infinity when nothing is hit within
  /// max_distance. `direction` need not be unit length; the distance is in units of it.
  /// Also returns the geometric unit normal at the hit through `normal` when non-null.
  float cast_ray(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction,
                 float max_distance, Eigen::Vector3f* normal = nullptr) const;

  /// True when anything lies along the ray within (0, max_distance] (rtcOccluded1: any hit, so
  /// cheaper than cast_ray). Same units as cast_ray.
  bool occluded(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction,
                float max_distance) const;

  /// The last error Embree reported on this map's device (empty when none); construction throws
  /// std::runtime_error with it instead of returning a broken map.
  std::string last_embree_error() const;

 private:
  TriangleMesh mesh_;
  Eigen::AlignedBox3f bounds_;
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
  // Written by Embree's error callback (possibly from its build threads).
  mutable std::mutex error_mutex_;
  std::string embree_error_;

  static void on_embree_error(void* user, RTCError code, const char* message);
};

}  // namespace raymcl
