#include "raymcl/service/rgb_decoder.hpp"

#include <exception>
#include <string>

#include "kinect/frame_msg_t.hpp"
#include "kinect/image_msg_t.hpp"

namespace raymcl::service {
namespace {

bool fail(Rejection& why, const char* reason, std::string message) {
  why.reason = reason;
  why.message = std::move(message);
  return false;
}

std::string field(std::string_view channel, const char* name) {
  std::string s(channel);
  s += ": kinect.image_msg_t.";
  s += name;
  return s;
}

std::string dims(long long w, long long h) { return std::to_string(w) + "×" + std::to_string(h); }

bool decode(const kinect::frame_msg_t& msg, RgbImage& out, Rejection& why, const JpegDecoder& jpeg,
            const DecodeLimits& limits, std::string_view channel) {
  const kinect::image_msg_t& im = msg.image;
  if (im.image_data_format == kinect::image_msg_t::VIDEO_NONE || im.image_data.empty())
    return fail(why, "no_image", std::string(channel) + ": frame carries no colour image");
  if (im.image_data_nbytes < 0 || static_cast<std::size_t>(im.image_data_nbytes) != im.image_data.size())
    return fail(why, "bad_size",
                field(channel, "image_data_nbytes") + " " + std::to_string(im.image_data_nbytes) +
                    " != payload " + std::to_string(im.image_data.size()) + " bytes");
  if (im.width <= 0 || im.height <= 0)
    return fail(why, "bad_size", field(channel, "width × height") + " " + dims(im.width, im.height) +
                                     " is not positive");
  if (im.width > limits.max_width || im.height > limits.max_height)
    return fail(why, "too_large",
                field(channel, "width × height") + " " + dims(im.width, im.height) +
                    " exceeds the limit " + dims(limits.max_width, limits.max_height));
  const std::size_t expected = 3 * static_cast<std::size_t>(im.width) * static_cast<std::size_t>(im.height);

  if (im.image_data_format == kinect::image_msg_t::VIDEO_RGB) {
    if (im.image_data.size() != expected)
      return fail(why, "bad_size",
                  field(channel, "image_data_nbytes") + " " + std::to_string(im.image_data.size()) +
                      " != 3·width·height = " + std::to_string(expected));
    out.rgb = im.image_data;
  } else if (im.image_data_format == kinect::image_msg_t::VIDEO_RGB_JPEG) {
    if (!jpeg)
      return fail(why, "bad_format",
                  field(channel, "image_data_format") + " VIDEO_RGB_JPEG 100 needs a JPEG decoder");
    RgbImage decoded;
    if (!jpeg(im.image_data.data(), im.image_data.size(), decoded))
      return fail(why, "jpeg", field(channel, "image_data") + " is not a decodable JPEG");
    if (decoded.width != im.width || decoded.height != im.height || decoded.rgb.size() != expected)
      return fail(why, "bad_size",
                  field(channel, "image_data") + " JPEG decodes to " +
                      dims(decoded.width, decoded.height) + ", the message claims " +
                      dims(im.width, im.height));
    out.rgb = std::move(decoded.rgb);
  } else {
    return fail(why, "bad_format",
                field(channel, "image_data_format") + " " +
                    std::to_string(static_cast<int>(im.image_data_format)) +
                    " is not supported (VIDEO_RGB 0 or VIDEO_RGB_JPEG 100)");
  }
  out.utime = msg.timestamp;
  out.width = im.width;
  out.height = im.height;
  return true;
}

}  // namespace

bool decode_rgb(const kinect::frame_msg_t& msg, RgbImage& out, Rejection& why, const JpegDecoder& jpeg,
                const DecodeLimits& limits, std::string_view channel) noexcept {
  try {
    return decode(msg, out, why, jpeg, limits, channel);
  } catch (const std::exception& e) {
    try {
      why.reason = "internal";
      why.message = std::string(channel) + ": colour decode failed: " + e.what();
    } catch (...) {
    }
  } catch (...) {
    why.reason = "internal";
  }
  return false;
}

}  // namespace raymcl::service
