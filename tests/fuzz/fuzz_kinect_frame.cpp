// Fuzz target: a raw KINECT_FRAME message (kinect.frame_msg_t) through the wire guard, LCM's
// decoder and the depth decoder (DEPTH_MM / DEPTH_11BIT / DEPTH_REGISTERED, NONE / ZLIB).
#include "fuzz_common.hpp"
#include "kinect/frame_msg_t.hpp"
#include "raymcl/service/depth_decoder.hpp"
#include "raymcl/service/wire_guard.hpp"

using namespace raymcl::service;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // Caps as the daemon's defaults, with a smaller image cap so that one input cannot make every
  // execution allocate 32 MiB (the default 4096² cap is exercised by the unit tests).
  WireLimits wire;
  DecodeLimits limits;
  limits.max_width = 1024;
  limits.max_height = 1024;
  kinect::frame_msg_t msg;
  Rejection why;
  if (!safe_decode(data, size, msg, why, wire)) {
    raymcl::fuzz::require(!why.reason.empty(), "safe_decode failed without a reason");
    return 0;
  }
  DepthImage image;
  why = {};
  if (decode_depth(msg, image, why, limits)) {
    raymcl::fuzz::require(image.width > 0 && image.height > 0 && image.width <= limits.max_width &&
                              image.height <= limits.max_height,
                          "decoded image size out of the limits");
    raymcl::fuzz::require(image.depth_mm.size() == static_cast<std::size_t>(image.width) * image.height,
                          "decoded image has the wrong pixel count");
    raymcl::fuzz::require(image.utime == msg.timestamp, "decoded image time is not the frame's");
  } else {
    raymcl::fuzz::require(!why.reason.empty() && !why.message.empty(),
                          "decode_depth failed without a reason and message");
  }
  return 0;
}
