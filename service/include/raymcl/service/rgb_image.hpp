#pragma once
/// \file rgb_image.hpp
/// A decoded colour frame in the project's canonical form: 8-bit R, G, B, row-major, whatever
/// the wire format it came in (raw or JPEG).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace raymcl::service {

struct RgbImage {
  std::int64_t utime = 0;         ///< Frame time (microseconds), from the message.
  int width = 0;                  ///< Columns.
  int height = 0;                 ///< Rows.
  std::vector<std::uint8_t> rgb;  ///< width × height × 3 bytes, R G B per pixel, row-major.

  const std::uint8_t* at(int u, int v) const {
    return rgb.data() + 3 * (static_cast<std::size_t>(v) * width + u);
  }
};

}  // namespace raymcl::service
