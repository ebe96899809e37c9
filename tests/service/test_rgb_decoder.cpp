// Colour decoding of kinect.frame_msg_t (service/rgb_decoder.hpp): raw RGB, JPEG through the
// caller's decoder, and every inconsistent claim refused with a reason naming the field.
#include <gtest/gtest.h>

#include <cstdint>
#include <stdexcept>
#include <vector>

#include "kinect/frame_msg_t.hpp"
#include "raymcl/service/rgb_decoder.hpp"

namespace {

using namespace raymcl::service;

kinect::frame_msg_t frame(int w, int h, std::int8_t format, std::vector<std::uint8_t> data) {
  kinect::frame_msg_t f{};
  f.timestamp = 99;
  f.image.width = static_cast<std::int16_t>(w);
  f.image.height = static_cast<std::int16_t>(h);
  f.image.image_data = std::move(data);
  f.image.image_data_nbytes = static_cast<std::int32_t>(f.image.image_data.size());
  f.image.image_data_format = format;
  return f;
}

/// A stand-in "JPEG": one byte per colour channel value, expanded to w×h.
JpegDecoder fake_jpeg(int w, int h) {
  return [w, h](const std::uint8_t* data, std::size_t size, RgbImage& out) {
    if (size < 3 || data[0] != 0xff) return false;
    out.width = w;
    out.height = h;
    out.rgb.assign(3 * static_cast<std::size_t>(w) * h, data[1]);
    return true;
  };
}

TEST(RgbDecoder, RawRgb) {
  std::vector<std::uint8_t> px(2 * 3 * 3);
  for (std::size_t i = 0; i < px.size(); ++i) px[i] = static_cast<std::uint8_t>(i);
  RgbImage out;
  Rejection why;
  ASSERT_TRUE(decode_rgb(frame(3, 2, kinect::image_msg_t::VIDEO_RGB, px), out, why)) << why.message;
  EXPECT_EQ(out.utime, 99);
  EXPECT_EQ(out.width, 3);
  EXPECT_EQ(out.height, 2);
  EXPECT_EQ(out.at(1, 1)[2], px[3 * 4 + 2]);
}

TEST(RgbDecoder, RawRgbOfTheWrongSize) {
  RgbImage out;
  Rejection why;
  EXPECT_FALSE(decode_rgb(
      frame(3, 2, kinect::image_msg_t::VIDEO_RGB, std::vector<std::uint8_t>(17)), out, why));
  EXPECT_EQ(why.reason, Reason::kBadSize);
  EXPECT_NE(why.message.find("KINECT_FRAME: kinect.image_msg_t.image_data_nbytes"),
            std::string::npos)
      << why.message;
}

TEST(RgbDecoder, NoImage) {
  RgbImage out;
  Rejection why;
  EXPECT_FALSE(decode_rgb(frame(0, 0, kinect::image_msg_t::VIDEO_NONE, {}), out, why));
  EXPECT_EQ(why.reason, Reason::kNoImage);
}

TEST(RgbDecoder, ClaimsAreChecked) {
  RgbImage out;
  Rejection why;
  auto f = frame(3, 2, kinect::image_msg_t::VIDEO_RGB, std::vector<std::uint8_t>(18));
  f.image.image_data_nbytes = 5;
  EXPECT_FALSE(decode_rgb(f, out, why));
  EXPECT_EQ(why.reason, Reason::kBadSize);
  EXPECT_FALSE(decode_rgb(
      frame(-3, 2, kinect::image_msg_t::VIDEO_RGB, std::vector<std::uint8_t>(18)), out, why));
  EXPECT_EQ(why.reason, Reason::kBadSize);
  EXPECT_FALSE(decode_rgb(
      frame(5000, 1, kinect::image_msg_t::VIDEO_RGB, std::vector<std::uint8_t>(15000)), out, why));
  EXPECT_EQ(why.reason, Reason::kOversized);
  EXPECT_FALSE(decode_rgb(
      frame(3, 2, kinect::image_msg_t::VIDEO_BAYER, std::vector<std::uint8_t>(6)), out, why));
  EXPECT_EQ(why.reason, Reason::kBadFormat);
}

TEST(RgbDecoder, JpegNeedsADecoder) {
  RgbImage out;
  Rejection why;
  const auto f = frame(4, 2, kinect::image_msg_t::VIDEO_RGB_JPEG, {0xff, 200, 0});
  EXPECT_FALSE(decode_rgb(f, out, why));
  EXPECT_EQ(why.reason, Reason::kBadFormat);
  ASSERT_TRUE(decode_rgb(f, out, why, fake_jpeg(4, 2))) << why.message;
  EXPECT_EQ(out.rgb.size(), 24u);
  EXPECT_EQ(out.rgb[5], 200);
}

TEST(RgbDecoder, JpegFailuresAreRejections) {
  RgbImage out;
  Rejection why;
  EXPECT_FALSE(decode_rgb(frame(4, 2, kinect::image_msg_t::VIDEO_RGB_JPEG, {0x00, 1, 2}), out, why,
                          fake_jpeg(4, 2)));
  EXPECT_EQ(why.reason, Reason::kJpeg);
  EXPECT_FALSE(decode_rgb(frame(4, 2, kinect::image_msg_t::VIDEO_RGB_JPEG, {0xff, 1, 2}), out, why,
                          fake_jpeg(5, 2)));
  EXPECT_EQ(why.reason, Reason::kBadSize);
  const JpegDecoder throws = [](const std::uint8_t*, std::size_t, RgbImage&) -> bool {
    throw std::runtime_error("boom");
  };
  EXPECT_FALSE(
      decode_rgb(frame(4, 2, kinect::image_msg_t::VIDEO_RGB_JPEG, {0xff, 1, 2}), out, why, throws));
  EXPECT_EQ(why.reason, Reason::kInternal);
}

}  // namespace
