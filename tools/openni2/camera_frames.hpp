#pragma once
/// \file camera_frames.hpp
/// One depth or colour image as read from an OpenNI2 stream, copied out of the driver's buffer
/// (rows packed, no stride), with the device timestamp.
#include <cstdint>
#include <vector>

namespace raymcl::openni2 {

struct DepthFrame {
  std::uint64_t device_us = 0;          ///< OpenNI2 frame timestamp (microseconds, device clock).
  int index = 0;                        ///< OpenNI2 frame index.
  int width = 0;                        ///< Columns.
  int height = 0;                       ///< Rows.
  std::vector<std::uint16_t> depth_mm;  ///< width × height, millimetres, 0 = no return.
};

struct ColourFrame {
  std::uint64_t device_us = 0;    ///< OpenNI2 frame timestamp (microseconds, device clock).
  int index = 0;                  ///< OpenNI2 frame index.
  int width = 0;                  ///< Columns.
  int height = 0;                 ///< Rows.
  std::vector<std::uint8_t> rgb;  ///< width × height × 3, R G B.
};

/// A depth frame and the colour frame taken with it, if any.
struct PairedFrame {
  DepthFrame depth;
  bool has_colour = false;
  ColourFrame colour;  ///< Valid when has_colour.
};

}  // namespace raymcl::openni2
