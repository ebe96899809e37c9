#pragma once
/// \file morton.hpp
/// Bit spreading for Morton (Z-order) codes: the code of a cell interleaves the bits of its
/// coordinates, so cells close on the curve are close in space. Used to order rays
/// (ray_caster.cpp) and particles (trace_order.cpp) for coherent traversal.
#include <cstdint>

namespace raymcl::detail {

/// The low 16 bits of v with a zero after each (one axis of a 2D Morton code: x | y << 1).
inline std::uint32_t spread_bits_2d(std::uint32_t v) {
  v &= 0xffff;
  v = (v | (v << 8)) & 0x00ff00ff;
  v = (v | (v << 4)) & 0x0f0f0f0f;
  v = (v | (v << 2)) & 0x33333333;
  v = (v | (v << 1)) & 0x55555555;
  return v;
}

/// The low 10 bits of v with two zeros after each (one axis of a 3D Morton code:
/// x | y << 1 | z << 2).
inline std::uint32_t spread_bits_3d(std::uint32_t v) {
  v &= 0x3ff;
  v = (v | (v << 16)) & 0x030000ff;
  v = (v | (v << 8)) & 0x0300f00f;
  v = (v | (v << 4)) & 0x030c30c3;
  v = (v | (v << 2)) & 0x09249249;
  return v;
}

}  // namespace raymcl::detail
