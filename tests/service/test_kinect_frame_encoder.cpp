// kinect.frame_msg_t encoding (docs/lcm_interface.md), shared by raymcl-sim and raymcl-openni2:
// every encoding decodes back to the same depth and colour through the service decoders and the
// wire guard, and bad colour payloads are refused.
#include <gtest/gtest.h>

#include <cstdint>
#include <stdexcept>
#include <vector>

#include "kinect/frame_msg_t.hpp"
#include "raymcl/service/depth_decoder.hpp"
#include "raymcl/service/kinect_frame_encoder.hpp"
#include "raymcl/service/rgb_decoder.hpp"
#include "raymcl/service/wire_guard.hpp"

namespace {

using namespace raymcl::service;

std::vector<std::uint16_t> depth_pattern(int w, int h) {
  std::vector<std::uint16_t> d(static_cast<std::size_t>(w) * h);
  for (std::size_t i = 0; i < d.size(); ++i)
    d[i] = static_cast<std::uint16_t>(i % 7 == 0 ? 0 : 400 + 13 * i);
  return d;
}

std::vector<std::uint8_t> rgb_pattern(int w, int h) {
  std::vector<std::uint8_t> c(3 * static_cast<std::size_t>(w) * h);
  for (std::size_t i = 0; i < c.size(); ++i) c[i] = static_cast<std::uint8_t>(i * 31);
  return c;
}

/// Encodes, puts on the wire and decodes back.
kinect::frame_msg_t round_trip(const kinect::frame_msg_t& msg) {
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(msg.getEncodedSize()));
  msg.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  kinect::frame_msg_t back;
  Rejection why;
  EXPECT_TRUE(safe_decode(bytes.data(), bytes.size(), back, why)) << why.message;
  return back;
}

TEST(KinectFrameEncoder, ZlibDepthAndRawRgbRoundTrip) {
  const int w = 16, h = 12;
  const auto depth = depth_pattern(w, h);
  const auto rgb = rgb_pattern(w, h);
  const auto msg = round_trip(encode_kinect_frame(42, w, h, depth.data(), rgb.data()));
  EXPECT_EQ(msg.timestamp, 42);
  EXPECT_EQ(msg.depth.timestamp, 42);
  EXPECT_EQ(msg.image.timestamp, 42);
  EXPECT_EQ(msg.depth.compression, kinect::depth_msg_t::COMPRESSION_ZLIB);
  EXPECT_EQ(msg.depth.depth_data_format, kinect::depth_msg_t::DEPTH_MM);
  EXPECT_EQ(msg.depth.uncompressed_size, w * h * 2);
  DepthImage d;
  Rejection why;
  ASSERT_TRUE(decode_depth(msg, d, why)) << why.message;
  EXPECT_EQ(d.depth_mm, depth);
  RgbImage c;
  ASSERT_TRUE(decode_rgb(msg, c, why)) << why.message;
  EXPECT_EQ(c.width, w);
  EXPECT_EQ(c.height, h);
  EXPECT_EQ(c.rgb, rgb);
}

TEST(KinectFrameEncoder, UncompressedDepthIsLittleEndian) {
  const int w = 5, h = 3;
  const auto depth = depth_pattern(w, h);
  const auto msg = round_trip(
      encode_kinect_frame(7, w, h, depth.data(), ColourPayload{}, DepthEncoding{false, 1}));
  EXPECT_EQ(msg.depth.compression, kinect::depth_msg_t::COMPRESSION_NONE);
  ASSERT_EQ(msg.depth.depth_data.size(), depth.size() * 2);
  EXPECT_EQ(msg.depth.depth_data[2], depth[1] & 0xff);
  EXPECT_EQ(msg.depth.depth_data[3], depth[1] >> 8);
  EXPECT_EQ(msg.image.image_data_format, kinect::image_msg_t::VIDEO_NONE);
  DepthImage d;
  Rejection why;
  ASSERT_TRUE(decode_depth(msg, d, why)) << why.message;
  EXPECT_EQ(d.depth_mm, depth);
  RgbImage c;
  EXPECT_FALSE(decode_rgb(msg, c, why));
  EXPECT_EQ(why.reason, Reason::kNoImage);
}

TEST(KinectFrameEncoder, ColourMayDifferInSizeFromDepth) {
  const auto depth = depth_pattern(8, 6);
  const auto rgb = rgb_pattern(16, 12);
  ColourPayload colour{16, 12, kinect::image_msg_t::VIDEO_RGB, rgb};
  const auto msg = round_trip(encode_kinect_frame(1, 8, 6, depth.data(), colour));
  EXPECT_EQ(msg.image.width, 16);
  EXPECT_EQ(msg.depth.width, 8);
}

TEST(KinectFrameEncoder, JpegPayloadIsCarriedAsIs) {
  const auto depth = depth_pattern(4, 4);
  const std::vector<std::uint8_t> jpeg{0xff, 0xd8, 1, 2, 3, 0xff, 0xd9};
  const auto msg = round_trip(encode_kinect_frame(
      1, 4, 4, depth.data(), ColourPayload{4, 4, kinect::image_msg_t::VIDEO_RGB_JPEG, jpeg}));
  EXPECT_EQ(msg.image.image_data_format, kinect::image_msg_t::VIDEO_RGB_JPEG);
  EXPECT_EQ(msg.image.image_data, jpeg);
}

TEST(KinectFrameEncoder, RefusesRawRgbOfTheWrongSize) {
  const auto depth = depth_pattern(4, 4);
  const std::vector<std::uint8_t> short_rgb(10);
  EXPECT_THROW(encode_kinect_frame(1, 4, 4, depth.data(),
                                   ColourPayload{4, 4, kinect::image_msg_t::VIDEO_RGB, short_rgb}),
               std::invalid_argument);
  EXPECT_THROW(encode_kinect_frame(1, 40000, 1, depth.data(), ColourPayload{}),
               std::invalid_argument);
}

}  // namespace
