// Depth payload decoding (docs/lcm_interface.md "Depth payloads"): formats, sizes, zlib and its
// bombs.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cstdint>
#include <vector>

#include "bot_core/image_t.hpp"
#include "bot_core/images_t.hpp"
#include "kinect/frame_msg_t.hpp"
#include "raymcl/service/depth_decoder.hpp"

namespace {

using raymcl::service::decode_depth;
using raymcl::service::DecodeLimits;
using raymcl::service::DepthImage;
using raymcl::service::disparity_to_mm;
using raymcl::service::KinectDisparityParams;
using raymcl::service::Reason;
using raymcl::service::Rejection;

std::vector<std::uint8_t> to_le16(const std::vector<std::uint16_t>& px) {
  std::vector<std::uint8_t> out;
  for (std::uint16_t v : px) {
    out.push_back(static_cast<std::uint8_t>(v & 0xff));
    out.push_back(static_cast<std::uint8_t>(v >> 8));
  }
  return out;
}

std::vector<std::uint8_t> zlib_compress(const std::vector<std::uint8_t>& raw) {
  uLongf n = compressBound(static_cast<uLong>(raw.size()));
  std::vector<std::uint8_t> out(n);
  EXPECT_EQ(compress(out.data(), &n, raw.data(), static_cast<uLong>(raw.size())), Z_OK);
  out.resize(n);
  return out;
}

/// A w×h test pattern with a zero (no return) pixel.
std::vector<std::uint16_t> pattern(int w, int h) {
  std::vector<std::uint16_t> px;
  for (int i = 0; i < w * h; ++i) {
    px.push_back(static_cast<std::uint16_t>(i == 1 ? 0 : 500 + 37 * i));
  }
  return px;
}

kinect::frame_msg_t kinect_frame(int w, int h, const std::vector<std::uint8_t>& payload,
                                 std::int8_t format, std::int8_t compression,
                                 std::int32_t uncompressed) {
  kinect::frame_msg_t f{};
  f.timestamp = 1234567;
  f.image.image_data_nbytes = 0;
  f.image.image_data_format = kinect::image_msg_t::VIDEO_NONE;
  f.depth.timestamp = 1234567;
  f.depth.width = static_cast<std::int16_t>(w);
  f.depth.height = static_cast<std::int16_t>(h);
  f.depth.depth_data = payload;
  f.depth.depth_data_nbytes = static_cast<std::int32_t>(payload.size());
  f.depth.depth_data_format = format;
  f.depth.compression = compression;
  f.depth.uncompressed_size = uncompressed;
  return f;
}

constexpr std::int8_t kMm = kinect::depth_msg_t::DEPTH_MM;
constexpr std::int8_t k11 = kinect::depth_msg_t::DEPTH_11BIT;
constexpr std::int8_t kNone = kinect::depth_msg_t::COMPRESSION_NONE;
constexpr std::int8_t kZlib = kinect::depth_msg_t::COMPRESSION_ZLIB;

TEST(DepthDecoder, KinectMillimetres) {
  const auto px = pattern(4, 3);
  DepthImage img;
  Rejection why;
  ASSERT_TRUE(decode_depth(kinect_frame(4, 3, to_le16(px), kMm, kNone, 0), img, why))
      << why.message;
  EXPECT_EQ(img.utime, 1234567);
  EXPECT_EQ(img.width, 4);
  EXPECT_EQ(img.height, 3);
  EXPECT_EQ(img.depth_mm, px);
  EXPECT_EQ(img.at(1, 0), 0);
  EXPECT_EQ(img.at(3, 2), 500 + 37 * 11);
}

TEST(DepthDecoder, DisparityConversionValues) {
  const KinectDisparityParams p;
  // z = 8·fx·b / (offset − d): 332.4756 / (1093.4753 − d) metres.
  EXPECT_EQ(disparity_to_mm(0, p), 304);
  EXPECT_EQ(disparity_to_mm(600, p), 674);
  EXPECT_EQ(disparity_to_mm(1000, p), 3557);
  EXPECT_EQ(disparity_to_mm(1090, p), 0);  // 95.7 m: beyond uint16 millimetres
  EXPECT_EQ(disparity_to_mm(1094, p), 0);  // past the offset: negative depth
  EXPECT_EQ(disparity_to_mm(2047, p), 0);  // the invalid marker
  EXPECT_EQ(disparity_to_mm(4000, p), 0);  // out of the 11-bit range
}

TEST(DepthDecoder, Kinect11BitFrame) {
  const std::vector<std::uint16_t> raw = {0, 600, 1000, 2047, 1094, 65535};
  DepthImage img;
  Rejection why;
  ASSERT_TRUE(decode_depth(kinect_frame(3, 2, to_le16(raw), k11, kNone, 0), img, why))
      << why.message;
  EXPECT_EQ(img.depth_mm, (std::vector<std::uint16_t>{304, 674, 3557, 0, 0, 0}));
}

TEST(DepthDecoder, KinectZlibRoundTrip) {
  const auto px = pattern(16, 8);
  const auto raw = to_le16(px);
  DepthImage img;
  Rejection why;
  ASSERT_TRUE(decode_depth(
      kinect_frame(16, 8, zlib_compress(raw), kMm, kZlib, static_cast<std::int32_t>(raw.size())),
      img, why))
      << why.message;
  EXPECT_EQ(img.depth_mm, px);
}

TEST(DepthDecoder, ZlibBombRejected) {
  // 4 MB of zeros compress to ~4 KB; the frame claims 4×4 pixels = 32 bytes.
  const auto bomb = zlib_compress(std::vector<std::uint8_t>(4u << 20, 0));
  ASSERT_LT(bomb.size(), 8192u);
  DepthImage img;
  Rejection why;
  EXPECT_FALSE(decode_depth(kinect_frame(4, 4, bomb, kMm, kZlib, 32), img, why));
  EXPECT_EQ(why.reason, Reason::kZlib);
  EXPECT_NE(why.message.find("KINECT_FRAME"), std::string::npos);
  // One byte more than claimed is refused too.
  const auto over = zlib_compress(std::vector<std::uint8_t>(33, 7));
  EXPECT_FALSE(decode_depth(kinect_frame(4, 4, over, kMm, kZlib, 32), img, why));
  EXPECT_EQ(why.reason, Reason::kZlib);
}

TEST(DepthDecoder, ZlibShortOrCorruptRejected) {
  const auto raw = to_le16(pattern(4, 4));
  auto z = zlib_compress(raw);
  DepthImage img;
  Rejection why;
  // Inflates to fewer bytes than claimed.
  const auto small = zlib_compress(std::vector<std::uint8_t>(raw.begin(), raw.end() - 2));
  EXPECT_FALSE(decode_depth(kinect_frame(4, 4, small, kMm, kZlib, 32), img, why));
  EXPECT_EQ(why.reason, Reason::kZlib);
  // Truncated stream.
  const std::vector<std::uint8_t> cut(z.begin(), z.begin() + static_cast<long>(z.size() / 2));
  EXPECT_FALSE(decode_depth(kinect_frame(4, 4, cut, kMm, kZlib, 32), img, why));
  EXPECT_EQ(why.reason, Reason::kZlib);
  // Garbage.
  EXPECT_FALSE(decode_depth(kinect_frame(4, 4, std::vector<std::uint8_t>(20, 0xAB), kMm, kZlib, 32),
                            img, why));
  EXPECT_EQ(why.reason, Reason::kZlib);
}

TEST(DepthDecoder, WrongSizesRejected) {
  const auto raw = to_le16(pattern(4, 3));
  DepthImage img;
  Rejection why;
  // Payload one pixel short.
  EXPECT_FALSE(decode_depth(
      kinect_frame(4, 3, std::vector<std::uint8_t>(raw.begin(), raw.end() - 2), kMm, kNone, 0), img,
      why));
  EXPECT_EQ(why.reason, Reason::kBadSize);
  // uncompressed_size disagrees with width·height·2: refused before inflating.
  EXPECT_FALSE(decode_depth(kinect_frame(4, 3, zlib_compress(raw), kMm, kZlib, 1 << 30), img, why));
  EXPECT_EQ(why.reason, Reason::kBadSize);
  EXPECT_NE(why.message.find("uncompressed_size"), std::string::npos);
  // Non-positive dimensions.
  EXPECT_FALSE(decode_depth(kinect_frame(-4, 3, raw, kMm, kNone, 0), img, why));
  EXPECT_EQ(why.reason, Reason::kBadSize);
  EXPECT_FALSE(decode_depth(kinect_frame(0, 0, {}, kMm, kNone, 0), img, why));
  EXPECT_EQ(why.reason, Reason::kBadSize);
  // Length field disagreeing with the vector (a message built in-process).
  auto f = kinect_frame(4, 3, raw, kMm, kNone, 0);
  f.depth.depth_data_nbytes = 1000;
  EXPECT_FALSE(decode_depth(f, img, why));
  EXPECT_EQ(why.reason, Reason::kBadSize);
  // Over the configured limit.
  DecodeLimits small;
  small.max_width = 2;
  EXPECT_FALSE(decode_depth(kinect_frame(4, 3, raw, kMm, kNone, 0), img, why, small));
  EXPECT_EQ(why.reason, Reason::kOversized);
}

TEST(DepthDecoder, UnsupportedFormatAndCompression) {
  const auto raw = to_le16(pattern(4, 3));
  DepthImage img;
  Rejection why;
  EXPECT_FALSE(decode_depth(
      kinect_frame(4, 3, raw, kinect::depth_msg_t::DEPTH_10BIT_PACKED, kNone, 0), img, why));
  EXPECT_EQ(why.reason, Reason::kBadFormat);
  EXPECT_FALSE(decode_depth(kinect_frame(4, 3, raw, kMm, 7, 0), img, why));
  EXPECT_EQ(why.reason, Reason::kBadCompression);
  // DEPTH_REGISTERED is millimetres unless disabled.
  EXPECT_TRUE(decode_depth(kinect_frame(4, 3, raw, kinect::depth_msg_t::DEPTH_REGISTERED, kNone, 0),
                           img, why));
  DecodeLimits strict;
  strict.accept_registered = false;
  EXPECT_FALSE(decode_depth(
      kinect_frame(4, 3, raw, kinect::depth_msg_t::DEPTH_REGISTERED, kNone, 0), img, why, strict));
  EXPECT_EQ(why.reason, Reason::kBadFormat);
}

/// images_t with an RGB image first and the depth image second.
bot_core::images_t openni_frame(int w, int h, int stride, const std::vector<std::uint8_t>& data,
                                std::int16_t depth_type, std::int32_t pixelformat) {
  bot_core::images_t m{};
  m.utime = 99;
  bot_core::image_t rgb{};
  rgb.utime = 99;
  rgb.width = w;
  rgb.height = h;
  rgb.row_stride = 3 * w;
  rgb.pixelformat = bot_core::image_t::PIXEL_FORMAT_RGB;
  rgb.data.assign(static_cast<std::size_t>(3 * w * h), 128);
  rgb.size = static_cast<std::int32_t>(rgb.data.size());
  rgb.nmetadata = 0;
  bot_core::image_t depth{};
  depth.utime = 99;
  depth.width = w;
  depth.height = h;
  depth.row_stride = stride;
  depth.pixelformat = pixelformat;
  depth.data = data;
  depth.size = static_cast<std::int32_t>(data.size());
  depth.nmetadata = 0;
  m.n_images = 2;
  m.image_types = {bot_core::images_t::LEFT, depth_type};
  m.images = {rgb, depth};
  return m;
}

/// Rows of `w` pixels padded to `stride` bytes with 0xEE.
std::vector<std::uint8_t> padded(const std::vector<std::uint16_t>& px, int w, int h, int stride) {
  std::vector<std::uint8_t> out;
  for (int v = 0; v < h; ++v) {
    const std::vector<std::uint16_t> row(px.begin() + v * w, px.begin() + (v + 1) * w);
    const auto bytes = to_le16(row);
    out.insert(out.end(), bytes.begin(), bytes.end());
    out.resize(out.size() + static_cast<std::size_t>(stride - 2 * w), 0xEE);
  }
  return out;
}

TEST(DepthDecoder, ImagesZippedWithRowStride) {
  const int w = 5, h = 4, stride = 16;  // 10 bytes of pixels + 6 of padding per row
  const auto px = pattern(w, h);
  DepthImage img;
  Rejection why;
  ASSERT_TRUE(decode_depth(
      openni_frame(w, h, stride, zlib_compress(padded(px, w, h, stride)),
                   bot_core::images_t::DEPTH_MM_ZIPPED, bot_core::image_t::PIXEL_FORMAT_INVALID),
      img, why))
      << why.message;
  EXPECT_EQ(img.utime, 99);
  EXPECT_EQ(img.width, w);
  EXPECT_EQ(img.height, h);
  EXPECT_EQ(img.depth_mm, px);
}

TEST(DepthDecoder, ImagesPlainVariants) {
  const int w = 5, h = 4;
  const auto px = pattern(w, h);
  DepthImage img;
  Rejection why;
  // Packed, LE_GRAY16, row_stride 0 meaning 2·width.
  ASSERT_TRUE(decode_depth(openni_frame(w, h, 0, to_le16(px), bot_core::images_t::DEPTH_MM,
                                        bot_core::image_t::PIXEL_FORMAT_LE_GRAY16),
                           img, why))
      << why.message;
  EXPECT_EQ(img.depth_mm, px);
  // Padded rows, last row's padding omitted.
  auto data = padded(px, w, h, 12);
  data.resize(data.size() - 2);
  ASSERT_TRUE(decode_depth(openni_frame(w, h, 12, data, bot_core::images_t::DEPTH_MM,
                                        bot_core::image_t::PIXEL_FORMAT_INVALID),
                           img, why))
      << why.message;
  EXPECT_EQ(img.depth_mm, px);
  // Big-endian 16-bit gray is byte-swapped.
  std::vector<std::uint8_t> be;
  for (std::uint16_t v : px) {
    be.push_back(static_cast<std::uint8_t>(v >> 8));
    be.push_back(static_cast<std::uint8_t>(v & 0xff));
  }
  ASSERT_TRUE(decode_depth(openni_frame(w, h, 2 * w, be, bot_core::images_t::DEPTH_MM,
                                        bot_core::image_t::PIXEL_FORMAT_BE_GRAY16),
                           img, why));
  EXPECT_EQ(img.depth_mm, px);
}

TEST(DepthDecoder, ImagesRejections) {
  const int w = 5, h = 4;
  const auto raw = to_le16(pattern(w, h));
  DepthImage img;
  Rejection why;
  EXPECT_FALSE(decode_depth(openni_frame(w, h, 0, raw, bot_core::images_t::RIGHT,
                                         bot_core::image_t::PIXEL_FORMAT_INVALID),
                            img, why));
  EXPECT_EQ(why.reason, Reason::kNoDepthImage);
  EXPECT_NE(why.message.find("OPENNI_FRAME"), std::string::npos);
  EXPECT_FALSE(decode_depth(
      openni_frame(w, h, 0, raw, bot_core::images_t::DEPTH_MM, bot_core::image_t::PIXEL_FORMAT_RGB),
      img, why));
  EXPECT_EQ(why.reason, Reason::kBadFormat);
  EXPECT_FALSE(decode_depth(openni_frame(w, h, 2 * w - 1, raw, bot_core::images_t::DEPTH_MM,
                                         bot_core::image_t::PIXEL_FORMAT_INVALID),
                            img, why));
  EXPECT_EQ(why.reason, Reason::kBadSize);
  const std::vector<std::uint8_t> short_raw(raw.begin() + 1, raw.end());
  EXPECT_FALSE(decode_depth(openni_frame(w, h, 0, short_raw, bot_core::images_t::DEPTH_MM,
                                         bot_core::image_t::PIXEL_FORMAT_INVALID),
                            img, why));
  EXPECT_EQ(why.reason, Reason::kBadSize);
  // Zipped bomb: inflates far beyond row_stride·height.
  const auto bomb = zlib_compress(std::vector<std::uint8_t>(4u << 20, 0));
  EXPECT_FALSE(decode_depth(openni_frame(w, h, 0, bomb, bot_core::images_t::DEPTH_MM_ZIPPED,
                                         bot_core::image_t::PIXEL_FORMAT_INVALID),
                            img, why));
  EXPECT_EQ(why.reason, Reason::kZlib);
  // A huge row_stride on a thin image must not buy a huge inflate buffer.
  EXPECT_FALSE(
      decode_depth(openni_frame(1, 4000, 1 << 30, bomb, bot_core::images_t::DEPTH_MM_ZIPPED,
                                bot_core::image_t::PIXEL_FORMAT_INVALID),
                   img, why));
  EXPECT_EQ(why.reason, Reason::kOversized);
  // n_images disagreeing with the arrays.
  auto m = openni_frame(w, h, 0, raw, bot_core::images_t::DEPTH_MM,
                        bot_core::image_t::PIXEL_FORMAT_INVALID);
  m.n_images = 3;
  EXPECT_FALSE(decode_depth(m, img, why));
  EXPECT_EQ(why.reason, Reason::kBadSize);
}

}  // namespace
