#include "raymcl/service/kinect_frame_encoder.hpp"

#include <zlib.h>

#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace raymcl::service {
namespace {

std::int16_t checked_dim(int value, const char* what) {
  if (value < 0 || value > std::numeric_limits<std::int16_t>::max())
    throw std::invalid_argument(std::string("kinect frame ") + what + " " + std::to_string(value) +
                                " does not fit an int16 field");
  return static_cast<std::int16_t>(value);
}

}  // namespace

kinect::frame_msg_t encode_kinect_frame(std::int64_t utime, int width, int height,
                                        const std::uint16_t* depth_mm, const ColourPayload& colour,
                                        const DepthEncoding& depth) {
  // Sizes first: the depth buffer is read for width·height pixels below (reading a 40000×1
  // "frame" out of a 4×4 buffer before refusing its width was a heap overflow under ASan).
  const std::int16_t depth_width = checked_dim(width, "depth width");
  const std::int16_t depth_height = checked_dim(height, "depth height");
  const std::size_t pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  kinect::frame_msg_t msg{};
  msg.timestamp = utime;

  msg.image.timestamp = utime;
  if (colour.format == kinect::image_msg_t::VIDEO_NONE) {
    msg.image.width = 0;
    msg.image.height = 0;
  } else {
    if (colour.format == kinect::image_msg_t::VIDEO_RGB &&
        colour.bytes.size() != 3 * static_cast<std::size_t>(colour.width) * colour.height)
      throw std::invalid_argument(
          "kinect frame VIDEO_RGB payload of " + std::to_string(colour.bytes.size()) +
          " bytes is not 3·" + std::to_string(colour.width) + "·" + std::to_string(colour.height));
    msg.image.width = checked_dim(colour.width, "colour width");
    msg.image.height = checked_dim(colour.height, "colour height");
    msg.image.image_data.assign(colour.bytes.begin(), colour.bytes.end());
  }
  msg.image.image_data_format = colour.format;
  msg.image.image_data_nbytes = static_cast<std::int32_t>(msg.image.image_data.size());

  // docs/frames.md: uint16 little-endian, whatever the host.
  std::vector<std::uint8_t> raw(2 * pixels);
  for (std::size_t i = 0; i < pixels; ++i) {
    raw[2 * i] = static_cast<std::uint8_t>(depth_mm[i] & 0xff);
    raw[2 * i + 1] = static_cast<std::uint8_t>(depth_mm[i] >> 8);
  }
  msg.depth.timestamp = utime;
  msg.depth.width = depth_width;
  msg.depth.height = depth_height;
  msg.depth.depth_data_format = kinect::depth_msg_t::DEPTH_MM;
  msg.depth.uncompressed_size = static_cast<std::int32_t>(raw.size());
  if (depth.zlib) {
    uLongf compressed_size = compressBound(static_cast<uLong>(raw.size()));
    msg.depth.depth_data.resize(compressed_size);
    if (compress2(msg.depth.depth_data.data(), &compressed_size, raw.data(),
                  static_cast<uLong>(raw.size()), depth.zlib_level) != Z_OK)
      throw std::runtime_error("zlib compression of the depth image failed");
    msg.depth.depth_data.resize(compressed_size);
    msg.depth.compression = kinect::depth_msg_t::COMPRESSION_ZLIB;
  } else {
    msg.depth.depth_data = std::move(raw);
    msg.depth.compression = kinect::depth_msg_t::COMPRESSION_NONE;
  }
  msg.depth.depth_data_nbytes = static_cast<std::int32_t>(msg.depth.depth_data.size());
  return msg;
}

kinect::frame_msg_t encode_kinect_frame(std::int64_t utime, int width, int height,
                                        const std::uint16_t* depth_mm, const std::uint8_t* rgb,
                                        int zlib_level) {
  ColourPayload colour;
  if (rgb) {
    colour.width = width;
    colour.height = height;
    colour.format = kinect::image_msg_t::VIDEO_RGB;
    colour.bytes = {rgb, 3 * static_cast<std::size_t>(width) * static_cast<std::size_t>(height)};
  }
  return encode_kinect_frame(utime, width, height, depth_mm, colour,
                             DepthEncoding{true, zlib_level});
}

}  // namespace raymcl::service
