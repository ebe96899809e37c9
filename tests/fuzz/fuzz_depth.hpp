#pragma once
/// \file fuzz_depth.hpp
/// The steps the depth-frame targets (kinect_frame, openni_images) share: the raw message
/// through the wire guard and LCM's decoder, then decode_depth, each checked for its promises.
/// Apart from fuzz_common.hpp because the mesh target links only the core.
#include <cstddef>
#include <cstdint>

#include "fuzz_common.hpp"
#include "raymcl/service/depth_decoder.hpp"
#include "raymcl/service/wire_guard.hpp"

namespace raymcl::fuzz {

/// Caps as the daemon's defaults, with a smaller image cap so that one input cannot make every
/// execution allocate 32 MiB (the default 4096² cap is exercised by the unit tests).
inline service::DecodeLimits depth_fuzz_limits() {
  service::DecodeLimits limits;
  limits.max_width = 1024;
  limits.max_height = 1024;
  return limits;
}

/// safe_decode; a refusal must carry a reason.
template <class Msg>
bool checked_safe_decode(const std::uint8_t* data, std::size_t size, Msg& msg,
                         const service::WireLimits& wire) {
  service::Rejection why;
  if (service::safe_decode(data, size, msg, why, wire)) return true;
  require(why.reason != service::Reason::kNone, "safe_decode failed without a reason");
  return false;
}

/// decode_depth; a decoded image is within `limits` with width·height pixels, a refusal carries
/// a reason and a message.
template <class Msg>
bool checked_decode_depth(const Msg& msg, service::DepthImage& image,
                          const service::DecodeLimits& limits) {
  service::Rejection why;
  if (service::decode_depth(msg, image, why, limits)) {
    require(image.width > 0 && image.height > 0 && image.width <= limits.max_width &&
                image.height <= limits.max_height,
            "decoded image size out of the limits");
    require(image.depth_mm.size() == static_cast<std::size_t>(image.width) * image.height,
            "decoded image has the wrong pixel count");
    return true;
  }
  require(why.reason != service::Reason::kNone && !why.message.empty(),
          "decode_depth failed without a reason and message");
  return false;
}

}  // namespace raymcl::fuzz
