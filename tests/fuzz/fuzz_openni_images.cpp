// Fuzz target: a raw OPENNI_FRAME message (bot_core.images_t) through the wire guard, LCM's
// decoder and the depth decoder (DEPTH_MM / DEPTH_MM_ZIPPED, row strides, byte orders).
#include "bot_core/images_t.hpp"
#include "fuzz_common.hpp"
#include "raymcl/service/depth_decoder.hpp"
#include "raymcl/service/wire_guard.hpp"

using namespace raymcl::service;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  WireLimits wire;
  DecodeLimits limits;
  limits.max_width = 1024;
  limits.max_height = 1024;
  bot_core::images_t msg;
  Rejection why;
  if (!safe_decode(data, size, msg, why, wire)) {
    raymcl::fuzz::require(!why.reason.empty(), "safe_decode failed without a reason");
    return 0;
  }
  raymcl::fuzz::require(msg.n_images >= 0 && msg.n_images <= wire.max_images,
                        "decoded n_images beyond the wire cap");
  DepthImage image;
  why = {};
  if (decode_depth(msg, image, why, limits)) {
    raymcl::fuzz::require(image.width > 0 && image.height > 0 && image.width <= limits.max_width &&
                              image.height <= limits.max_height,
                          "decoded image size out of the limits");
    raymcl::fuzz::require(image.depth_mm.size() == static_cast<std::size_t>(image.width) * image.height,
                          "decoded image has the wrong pixel count");
  } else {
    raymcl::fuzz::require(!why.reason.empty() && !why.message.empty(),
                          "decode_depth failed without a reason and message");
  }
  return 0;
}
