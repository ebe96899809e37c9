#pragma once
/// \file kinect_frame_encoder.hpp
/// An RGB-D frame as kinect.frame_msg_t (docs/lcm_interface.md): depth DEPTH_MM (uint16 mm,
/// little-endian), zlib-compressed (COMPRESSION_ZLIB, uncompressed_size = w·h·2) or raw
/// (COMPRESSION_NONE); colour VIDEO_RGB raw, VIDEO_RGB_JPEG, or VIDEO_NONE when there is none. Used
/// by the simulator and the OpenNI2 driver.
#include <cstdint>
#include <span>

#include "kinect/frame_msg_t.hpp"

namespace raymcl::service {

/// How the depth half is carried.
struct DepthEncoding {
  bool zlib = true;    ///< COMPRESSION_ZLIB over the whole uint16 buffer; false = COMPRESSION_NONE.
  int zlib_level = 1;  ///< zlib level 1 (fastest, keeps 30 Hz cheap) … 9 (smallest).
};

/// The colour half, already in its wire format (the encoder copies the bytes, it does not
/// convert them).
struct ColourPayload {
  int width = 0;                                         ///< Pixels (0 with VIDEO_NONE).
  int height = 0;                                        ///< Pixels (0 with VIDEO_NONE).
  std::int8_t format = kinect::image_msg_t::VIDEO_NONE;  ///< VIDEO_RGB (3·w·h bytes, R G B
                                                         ///< row-major), VIDEO_RGB_JPEG or
                                                         ///< VIDEO_NONE.
  std::span<const std::uint8_t> bytes;                   ///< The payload (empty with VIDEO_NONE).
};

/// Builds the message; every timestamp (frame, image, depth) is `utime`. `depth_mm` holds
/// width·height pixels. Throws std::invalid_argument for a VIDEO_RGB payload whose size is not
/// 3·w·h or dimensions that do not fit the message's int16 fields, std::runtime_error when zlib
/// fails.
kinect::frame_msg_t encode_kinect_frame(std::int64_t utime, int width, int height,
                                        const std::uint16_t* depth_mm, const ColourPayload& colour,
                                        const DepthEncoding& depth = {});

/// The simulator's form: colour `rgb` (3·width·height bytes, same size as the depth) raw, or
/// VIDEO_NONE when null; depth zlib at `zlib_level`.
kinect::frame_msg_t encode_kinect_frame(std::int64_t utime, int width, int height,
                                        const std::uint16_t* depth_mm, const std::uint8_t* rgb,
                                        int zlib_level = 1);

}  // namespace raymcl::service
