#pragma once
/// \file depth_decoder.hpp
/// Depth payloads of the two RGB-D frame types on the bus → DepthImage (docs/lcm_interface.md
/// "Depth payloads"): kinect.frame_msg_t (DEPTH_MM, DEPTH_11BIT, optionally zlib) and
/// bot_core.images_t (the DEPTH_MM or DEPTH_MM_ZIPPED image). Every size the message claims is
/// checked before it is used, the image size against the intrinsics (FrameSizeRule) before the
/// payload is inflated, zlib output is capped at the claimed size (zlib bombs are refused), and
/// no exception escapes: a bad frame is a Rejection, never a crash.
#include <cstdint>
#include <string_view>

#include "raymcl/service/depth_image.hpp"
#include "raymcl/service/frame_size_rule.hpp"
#include "raymcl/service/rejection.hpp"

namespace bot_core {
class images_t;
}
namespace kinect {
class frame_msg_t;
}

namespace raymcl::service {

/// Raw Kinect disparity → depth, z = 8·fx·b / (offset − d) metres (docs/lcm_interface.md).
struct KinectDisparityParams {
  double fx = 576.0976;          ///< IR focal length (pixels) of the conversion.
  double baseline_m = 0.07214;   ///< IR projector–camera baseline (m).
  double offset = 1093.4753;     ///< Disparity offset (raw units).
  std::uint16_t invalid = 2047;  ///< Raw value meaning "no return"; this and above map to 0.
};

struct DecodeLimits {
  int max_width = 4096;           ///< Widest accepted depth image (pixels); wider is "oversized".
  int max_height = 4096;          ///< Tallest accepted depth image (pixels); taller is "oversized".
  bool accept_registered = true;  ///< Treat kinect DEPTH_REGISTERED (libfreenect: mm, aligned
                                  ///< to the RGB camera) as millimetres like DEPTH_MM.
  KinectDisparityParams disparity;  ///< Conversion for kinect DEPTH_11BIT.
};

/// Millimetres for one raw 11-bit disparity value; 0 for invalid or out-of-range (depth ≤ 0 or
/// beyond 65.535 m) values.
std::uint16_t disparity_to_mm(std::uint16_t raw, const KinectDisparityParams& params) noexcept;

/// Decodes the depth half of a kinect.frame_msg_t. Accepts depth_data_format DEPTH_MM (and
/// DEPTH_REGISTERED when enabled) and DEPTH_11BIT; compression NONE or ZLIB. A size `rule`
/// refuses is wrong_size, found before the payload is unpacked or inflated. On failure returns
/// false, leaves `out` unspecified and fills `why` with a reason among bad_size, oversized,
/// wrong_size, bad_format, bad_compression, zlib, internal and a message naming `channel` and the
/// field.
bool decode_depth(const kinect::frame_msg_t& msg, DepthImage& out, Rejection& why,
                  const DecodeLimits& limits = {}, std::string_view channel = "KINECT_FRAME",
                  const FrameSizeRule& rule = {}) noexcept;

/// Decodes the depth image of a bot_core.images_t: the first image whose type is DEPTH_MM or
/// DEPTH_MM_ZIPPED (zlib). pixelformat may be INVALID, ANY or LE_GRAY16 (BE_GRAY16 is
/// byte-swapped); row_stride 0 means 2·width, otherwise rows are `row_stride` bytes apart (the
/// last row may omit its padding). Reasons as above plus no_depth_image.
bool decode_depth(const bot_core::images_t& msg, DepthImage& out, Rejection& why,
                  const DecodeLimits& limits = {}, std::string_view channel = "OPENNI_FRAME",
                  const FrameSizeRule& rule = {}) noexcept;

}  // namespace raymcl::service
