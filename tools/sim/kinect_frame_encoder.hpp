#pragma once
/// \file kinect_frame_encoder.hpp
/// A simulated RGB-D frame as kinect.frame_msg_t (SPEC §4): depth DEPTH_MM (uint16 mm,
/// little-endian) zlib-compressed (COMPRESSION_ZLIB, uncompressed_size = w·h·2), colour
/// VIDEO_RGB raw, or VIDEO_NONE when there is none.
#include <cstdint>

#include "kinect/frame_msg_t.hpp"

namespace raymcl::sim {

/// Builds the message; `rgb` (3·width·height bytes) may be null. Throws std::runtime_error when
/// zlib fails. zlib_level 1 (fastest) keeps 30 Hz live publishing cheap.
kinect::frame_msg_t encode_kinect_frame(std::int64_t utime, int width, int height, const std::uint16_t* depth_mm,
                                        const std::uint8_t* rgb, int zlib_level = 1);

}  // namespace raymcl::sim
