#include "kinect_frame_encoder.hpp"

#include <zlib.h>

#include <cstring>
#include <stdexcept>
#include <vector>

namespace raymcl::sim {

kinect::frame_msg_t encode_kinect_frame(std::int64_t utime, int width, int height, const std::uint16_t* depth_mm,
                                        const std::uint8_t* rgb, int zlib_level) {
  const std::size_t pixels = static_cast<std::size_t>(width) * height;
  kinect::frame_msg_t msg{};
  msg.timestamp = utime;

  msg.image.timestamp = utime;
  if (rgb) {
    msg.image.width = static_cast<std::int16_t>(width);
    msg.image.height = static_cast<std::int16_t>(height);
    msg.image.image_data.assign(rgb, rgb + 3 * pixels);
    msg.image.image_data_format = kinect::image_msg_t::VIDEO_RGB;
  } else {
    msg.image.width = 0;
    msg.image.height = 0;
    msg.image.image_data_format = kinect::image_msg_t::VIDEO_NONE;
  }
  msg.image.image_data_nbytes = static_cast<std::int32_t>(msg.image.image_data.size());

  // SPEC §1: uint16 little-endian, whatever the host.
  std::vector<std::uint8_t> raw(2 * pixels);
  for (std::size_t i = 0; i < pixels; ++i) {
    raw[2 * i] = static_cast<std::uint8_t>(depth_mm[i] & 0xff);
    raw[2 * i + 1] = static_cast<std::uint8_t>(depth_mm[i] >> 8);
  }
  uLongf compressed_size = compressBound(static_cast<uLong>(raw.size()));
  msg.depth.depth_data.resize(compressed_size);
  if (compress2(msg.depth.depth_data.data(), &compressed_size, raw.data(), static_cast<uLong>(raw.size()),
                zlib_level) != Z_OK)
    throw std::runtime_error("zlib compression of the depth image failed");
  msg.depth.depth_data.resize(compressed_size);
  msg.depth.timestamp = utime;
  msg.depth.width = static_cast<std::int16_t>(width);
  msg.depth.height = static_cast<std::int16_t>(height);
  msg.depth.depth_data_nbytes = static_cast<std::int32_t>(compressed_size);
  msg.depth.depth_data_format = kinect::depth_msg_t::DEPTH_MM;
  msg.depth.compression = kinect::depth_msg_t::COMPRESSION_ZLIB;
  msg.depth.uncompressed_size = static_cast<std::int32_t>(raw.size());
  return msg;
}

}  // namespace raymcl::sim
