#pragma once
/// \file embree_ray.hpp
/// Internal to the raymcl libraries (not part of the API): one Embree ray for the single-ray
/// queries (Map::cast_ray and occluded, the free-space scan): the fields Embree never writes set
/// (docs/references.md "Embree": mask −1, flags 0) and the hit marked empty.
#include <embree3/rtcore.h>

#include <Eigen/Core>

namespace raymcl::detail {

/// A ray from `origin` along `direction` over [tnear, tfar], ready for rtcIntersect1 (or, its
/// .ray, for rtcOccluded1).
inline RTCRayHit make_ray_hit(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction,
                              float tnear, float tfar) {
  RTCRayHit rh;
  rh.ray.org_x = origin.x();
  rh.ray.org_y = origin.y();
  rh.ray.org_z = origin.z();
  rh.ray.tnear = tnear;
  rh.ray.dir_x = direction.x();
  rh.ray.dir_y = direction.y();
  rh.ray.dir_z = direction.z();
  rh.ray.time = 0.f;
  rh.ray.tfar = tfar;
  rh.ray.mask = static_cast<unsigned>(-1);
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  return rh;
}

}  // namespace raymcl::detail
