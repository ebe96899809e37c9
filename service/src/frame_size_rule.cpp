#include "raymcl/service/frame_size_rule.hpp"

#include <cstdint>
#include <string>

namespace raymcl::service {

FrameSizeRule FrameSizeRule::of(const Intrinsics& intrinsics, const DecimationOptions& decimation) {
  return {intrinsics.width, intrinsics.height, decimation.width, decimation.height};
}

std::optional<Rejection> FrameSizeRule::check(int w, int h, std::string_view channel) const {
  if (width <= 0 || height <= 0 || (w == width && h == height)) return std::nullopt;
  const auto size = [](int a, int b) { return std::to_string(a) + "x" + std::to_string(b); };
  std::string message(channel);
  message += ": depth frame is " + size(w, h);
  // Exact in 64 bits: sizes are at most 2^15 (int16 on the wire) or the decode limits.
  const bool same_aspect =
      static_cast<std::int64_t>(w) * height == static_cast<std::int64_t>(h) * width;
  if (!same_aspect) {
    message += ", intrinsics say " + size(width, height) + " (another aspect ratio)";
    return Rejection{Reason::kWrongSize, message};
  }
  if (w < min_width || h < min_height) {
    message += ", smaller than the likelihood image " + size(min_width, min_height);
    return Rejection{Reason::kWrongSize, message};
  }
  return std::nullopt;
}

Intrinsics intrinsics_for_frame(const Intrinsics& configured, int w, int h) {
  if (w == configured.width && h == configured.height) return configured;
  return configured.scaled(w, h);
}

}  // namespace raymcl::service
