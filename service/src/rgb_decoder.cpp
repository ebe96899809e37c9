#include "raymcl/service/rgb_decoder.hpp"

#include <exception>
#include <string>

#include "decode_checks.hpp"
#include "kinect/frame_msg_t.hpp"
#include "kinect/image_msg_t.hpp"

namespace raymcl::service {
namespace {

using detail::dims;
using detail::fail;

std::string field(std::string_view channel, const char* name) {
  return detail::where(channel, "kinect.image_msg_t.") + name;
}

bool decode(const kinect::frame_msg_t& msg, RgbImage& out, Rejection& why, const JpegDecoder& jpeg,
            const DecodeLimits& limits, std::string_view channel) {
  const kinect::image_msg_t& im = msg.image;
  if (im.image_data_format == kinect::image_msg_t::VIDEO_NONE || im.image_data.empty())
    return fail(why, Reason::kNoImage, std::string(channel) + ": frame carries no colour image");
  if (im.image_data_nbytes < 0 ||
      static_cast<std::size_t>(im.image_data_nbytes) != im.image_data.size())
    return fail(why, Reason::kBadSize,
                field(channel, "image_data_nbytes") + " " + std::to_string(im.image_data_nbytes) +
                    " != payload " + std::to_string(im.image_data.size()) + " bytes");
  const std::string size_name = field(channel, "width × height");
  if (!detail::check_dims(im.width, im.height, limits, size_name, size_name, why)) return false;
  const std::size_t expected =
      3 * static_cast<std::size_t>(im.width) * static_cast<std::size_t>(im.height);

  if (im.image_data_format == kinect::image_msg_t::VIDEO_RGB) {
    if (im.image_data.size() != expected)
      return fail(why, Reason::kBadSize,
                  field(channel, "image_data_nbytes") + " " + std::to_string(im.image_data.size()) +
                      " != 3·width·height = " + std::to_string(expected));
    out.rgb = im.image_data;
  } else if (im.image_data_format == kinect::image_msg_t::VIDEO_RGB_JPEG) {
    if (!jpeg)
      return fail(why, Reason::kBadFormat,
                  field(channel, "image_data_format") + " VIDEO_RGB_JPEG 100 needs a JPEG decoder");
    RgbImage decoded;
    if (!jpeg(im.image_data.data(), im.image_data.size(), decoded))
      return fail(why, Reason::kJpeg, field(channel, "image_data") + " is not a decodable JPEG");
    if (decoded.width != im.width || decoded.height != im.height || decoded.rgb.size() != expected)
      return fail(why, Reason::kBadSize,
                  field(channel, "image_data") + " JPEG decodes to " +
                      dims(decoded.width, decoded.height) + ", the message claims " +
                      dims(im.width, im.height));
    out.rgb = std::move(decoded.rgb);
  } else {
    return fail(why, Reason::kBadFormat,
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

bool decode_rgb(const kinect::frame_msg_t& msg, RgbImage& out, Rejection& why,
                const JpegDecoder& jpeg, const DecodeLimits& limits,
                std::string_view channel) noexcept {
  try {
    return decode(msg, out, why, jpeg, limits, channel);
  } catch (const std::exception& e) {
    try {
      why.reason = Reason::kInternal;
      why.message = std::string(channel) + ": colour decode failed: " + e.what();
    } catch (...) {
    }
  } catch (...) {
    why.reason = Reason::kInternal;
  }
  return false;
}

}  // namespace raymcl::service
