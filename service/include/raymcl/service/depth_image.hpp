#pragma once
/// \file depth_image.hpp
/// A decoded depth frame in the project's canonical form (docs/frames.md: uint16 millimetres,
/// 0 = no return), independent of the wire type it came from.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace raymcl::service {

struct DepthImage {
  std::int64_t utime = 0;               ///< Frame time (microseconds), from the message.
  int width = 0;                        ///< Columns.
  int height = 0;                       ///< Rows.
  std::vector<std::uint16_t> depth_mm;  ///< Row-major, width × height, millimetres, 0 = no return.
  int camera = 0;  ///< Index of the camera it came from (by its channel, camera_rig.hpp).

  std::uint16_t at(int u, int v) const { return depth_mm[static_cast<std::size_t>(v) * width + u]; }
};

}  // namespace raymcl::service
