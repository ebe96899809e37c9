// Fuzz target: a raw OPENNI_FRAME message (bot_core.images_t) through the wire guard, LCM's
// decoder and the depth decoder (DEPTH_MM / DEPTH_MM_ZIPPED, row strides, byte orders).
#include "bot_core/images_t.hpp"
#include "fuzz_depth.hpp"

using namespace raymcl::service;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  WireLimits wire;
  const DecodeLimits limits = raymcl::fuzz::depth_fuzz_limits();
  bot_core::images_t msg;
  if (!raymcl::fuzz::checked_safe_decode(data, size, msg, wire)) return 0;
  raymcl::fuzz::require(msg.n_images >= 0 && msg.n_images <= wire.max_images,
                        "decoded n_images beyond the wire cap");
  DepthImage image;
  raymcl::fuzz::checked_decode_depth(msg, image, limits);
  return 0;
}
