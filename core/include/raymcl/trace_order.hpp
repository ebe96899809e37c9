#pragma once
/// \file trace_order.hpp
/// The order in which a cloud's particles are ray-cast: spatially coherent, so that particles
/// traced one after another see the same walls and the BVH nodes and triangles they touch are
/// still in cache. Only the order of the work changes: each particle's weight is its own.
#include <cstdint>
#include <vector>

#include "raymcl/particle_cloud.hpp"

namespace raymcl {

/// Fills `order` with particle indices (low 32 bits of each entry; the high bits hold the sort
/// key): a Z-order curve over 2 m cells of the map's x, y, then the octant of the viewing
/// direction `view_axis_body` (a body-frame unit vector, e.g. a camera's optical axis). A cloud
/// spanning at most 8 m in x and y is left in index order: its particles look at the same part
/// of the map anyway (a tracking cloud). O(n): a stable radix sort, ties in index order.
/// `scratch` is working storage. Precondition: fewer than 2³² particles.
void coherent_trace_order(const std::vector<Particle>& particles,
                          const Eigen::Vector3d& view_axis_body, std::vector<std::uint64_t>& order,
                          std::vector<std::uint64_t>& scratch);

/// The order for packets across particles (docs/ray_casting.md §3), where K consecutive entries
/// are one packet's lanes and must look alike: a 3D Z-order curve over the particles' x, y (m)
/// and heading of `view_axis_body` relative to the cloud's mean heading (wrapped to ±π, scaled
/// by 3 m per radian), on one grid of 1024 cells along the largest of the three ranges.
/// Same layout, scratch and precondition as coherent_trace_order; ties in index order.
void block_trace_order(const std::vector<Particle>& particles,
                       const Eigen::Vector3d& view_axis_body, std::vector<std::uint64_t>& order,
                       std::vector<std::uint64_t>& scratch);

}  // namespace raymcl
