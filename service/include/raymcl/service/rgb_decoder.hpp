#pragma once
/// \file rgb_decoder.hpp
/// The colour half of a kinect.frame_msg_t → RgbImage, beside depth_decoder.hpp: VIDEO_RGB raw
/// here, VIDEO_RGB_JPEG through a JPEG decoder the caller supplies (the service library does not
/// link an image codec; raymcl-vo passes one built on OpenCV's imdecode). As with depth, every
/// claimed size is checked first and no exception escapes: a bad image is a Rejection.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string_view>

#include "raymcl/service/depth_decoder.hpp"
#include "raymcl/service/rejection.hpp"
#include "raymcl/service/rgb_image.hpp"

namespace kinect {
class frame_msg_t;
}

namespace raymcl::service {

/// Decodes a JPEG stream into out.width, out.height and out.rgb (R G B); returns false when the
/// stream is not a decodable JPEG. May throw (caught by decode_rgb).
using JpegDecoder = std::function<bool(const std::uint8_t* data, std::size_t size, RgbImage& out)>;

/// Decodes the image half of a kinect.frame_msg_t. Accepts image_data_format VIDEO_RGB
/// (3·width·height bytes) and, when `jpeg` is set, VIDEO_RGB_JPEG (the decoded size must match
/// the message's width and height). On failure returns false and fills `why` with a reason among
/// "no_image" (VIDEO_NONE or an empty payload), "bad_size", "oversized" (limits.max_width,
/// max_height), "bad_format" (another format, or JPEG without a decoder), "jpeg" (undecodable),
/// "internal", and a message naming `channel` and the field.
bool decode_rgb(const kinect::frame_msg_t& msg, RgbImage& out, Rejection& why,
                const JpegDecoder& jpeg = {}, const DecodeLimits& limits = {},
                std::string_view channel = "KINECT_FRAME") noexcept;

}  // namespace raymcl::service
