#pragma once
/// \file embree_packet.hpp
/// Internal to the raymcl libraries (not part of the API): Embree ray-packet plumbing shared by the
/// packet tracers (ray_caster, depth_renderer): one trait per packet width, the packet width a
/// device and CPU support best, and the per-lane fields that stay constant while a packet is
/// re-used.
#include <embree3/rtcore.h>

#include <cstddef>

#include "raymcl/ray_caster.hpp"

namespace raymcl::detail {

/// rtcIntersect{4,8,16} and their ray-hit structures, by packet width.
template <int K>
struct EmbreePacket;
template <>
struct EmbreePacket<4> {
  using RayHit = RTCRayHit4;
  static void intersect(const int* valid, RTCScene scene, RTCIntersectContext* context,
                        RayHit* rayhit) {
    rtcIntersect4(valid, scene, context, rayhit);
  }
};
template <>
struct EmbreePacket<8> {
  using RayHit = RTCRayHit8;
  static void intersect(const int* valid, RTCScene scene, RTCIntersectContext* context,
                        RayHit* rayhit) {
    rtcIntersect8(valid, scene, context, rayhit);
  }
};
template <>
struct EmbreePacket<16> {
  using RayHit = RTCRayHit16;
  static void intersect(const int* valid, RTCScene scene, RTCIntersectContext* context,
                        RayHit* rayhit) {
    rtcIntersect16(valid, scene, context, rayhit);
  }
};

/// The packet width to trace with: `requested` (4, 8, 16) when non-zero, else the widest the CPU
/// runs natively (16 on AVX-512, 8 on AVX2, else 4) narrowed to what this Embree build supports
/// on `device` (a CPU may offer wider SIMD than the library was compiled for).
inline int choose_packet_width(RTCDevice device, int requested) {
  if (requested != 0) return requested;
  int width = RayCaster::native_packet_width();
  if (width == 16 && !rtcGetDeviceProperty(device, RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED))
    width = 8;
  if (width == 8 && !rtcGetDeviceProperty(device, RTC_DEVICE_PROPERTY_NATIVE_RAY8_SUPPORTED))
    width = 4;
  return width;
}

/// Sets the lane fields Embree never writes (origin, tnear, time, mask, id, flags) for every lane
/// of a packet, so a packet can be re-used with only directions, tfar and hit IDs reset
/// (docs/references.md "Embree": mask −1, flags 0).
template <int K>
void init_packet_lanes(typename EmbreePacket<K>::RayHit& rh, float org_x, float org_y, float org_z,
                       float tnear) {
  for (int k = 0; k < K; ++k) {
    rh.ray.org_x[k] = org_x;
    rh.ray.org_y[k] = org_y;
    rh.ray.org_z[k] = org_z;
    rh.ray.tnear[k] = tnear;
    rh.ray.time[k] = 0.f;
    rh.ray.mask[k] = static_cast<unsigned>(-1);
    rh.ray.id[k] = static_cast<unsigned>(k);
    rh.ray.flags[k] = 0;
  }
}

}  // namespace raymcl::detail
