// Fuzz target: a raw KINECT_FRAME message (kinect.frame_msg_t) through the wire guard, LCM's
// decoder and the depth decoder (DEPTH_MM / DEPTH_11BIT / DEPTH_REGISTERED, NONE / ZLIB).
#include "fuzz_depth.hpp"
#include "kinect/frame_msg_t.hpp"

using namespace raymcl::service;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  WireLimits wire;
  const DecodeLimits limits = raymcl::fuzz::depth_fuzz_limits();
  kinect::frame_msg_t msg;
  if (!raymcl::fuzz::checked_safe_decode(data, size, msg, wire)) return 0;
  DepthImage image;
  if (raymcl::fuzz::checked_decode_depth(msg, image, limits))
    raymcl::fuzz::require(image.utime == msg.timestamp, "decoded image time is not the frame's");
  return 0;
}
