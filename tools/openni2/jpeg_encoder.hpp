#pragma once
/// \file jpeg_encoder.hpp
/// RGB frames → JPEG for VIDEO_RGB_JPEG (OpenCV imencode).
#include <cstdint>
#include <vector>

namespace raymcl::openni2 {

/// JPEG of a width × height R G B image at `quality` (1–100). Throws std::runtime_error when
/// OpenCV cannot encode it.
std::vector<std::uint8_t> encode_jpeg(const std::uint8_t* rgb, int width, int height, int quality);

}  // namespace raymcl::openni2
