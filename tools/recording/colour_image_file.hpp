#pragma once
/// \file colour_image_file.hpp
/// Colour images (PNG or JPEG, files or message payloads) → 8-bit R G B through OpenCV, with
/// errors naming the file.
#include <cstdint>
#include <string>
#include <vector>

#include "raymcl/service/rgb_decoder.hpp"
#include "raymcl/service/rgb_image.hpp"

namespace raymcl::recording {

/// Whether `bytes` look like a whole JPEG stream (starts with SOI, ends with EOI). A truncated
/// JPEG decodes with a libjpeg warning on stderr and grey rows; this keeps such a file out.
bool is_complete_jpeg(const std::vector<std::uint8_t>& bytes);

/// Decodes an encoded image (anything OpenCV's imdecode reads) into `out`'s size and R G B
/// bytes (imdecode gives B G R); false when it does not decode.
bool decode_colour_bytes(const std::uint8_t* data, std::size_t size, service::RgbImage& out);

/// decode_colour_bytes as the service's JPEG decoder, for VIDEO_RGB_JPEG colour in messages.
service::JpegDecoder opencv_jpeg_decoder();

/// Reads a PNG or JPEG colour image. Throws std::runtime_error("<path>: <what>") for a missing,
/// truncated or undecodable file.
service::RgbImage read_colour_image(const std::string& path);

}  // namespace raymcl::recording
