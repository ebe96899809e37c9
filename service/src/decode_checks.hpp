#pragma once
/// \file decode_checks.hpp
/// Private to service/src: the refusals the payload decoders (depth_decoder, rgb_decoder) share,
/// so that both word their Rejections the same way: "<channel>: <field> <detail>".
#include <string>
#include <string_view>
#include <utility>

#include "raymcl/service/depth_decoder.hpp"
#include "raymcl/service/rejection.hpp"

namespace raymcl::service::detail {

/// Fills `why` and returns false, so that a check reads `return fail(why, ...)`.
inline bool fail(Rejection& why, Reason reason, std::string message) {
  why.reason = reason;
  why.message = std::move(message);
  return false;
}

/// "<channel>: <field>", the start of every message.
inline std::string where(std::string_view channel, std::string_view field) {
  std::string s(channel);
  s += ": ";
  s += field;
  return s;
}

/// "W×H".
inline std::string dims(long long width, long long height) {
  return std::to_string(width) + "×" + std::to_string(height);
}

/// Image size sanity: bad_size for a side that is not positive ("<size_name> W×H is not
/// positive"), oversized beyond `limits` ("<image_name> W×H exceeds the limit MW×MH").
inline bool check_dims(long long width, long long height, const DecodeLimits& limits,
                       const std::string& size_name, const std::string& image_name,
                       Rejection& why) {
  if (width <= 0 || height <= 0) {
    return fail(why, Reason::kBadSize, size_name + " " + dims(width, height) + " is not positive");
  }
  if (width > limits.max_width || height > limits.max_height) {
    return fail(why, Reason::kOversized,
                image_name + " " + dims(width, height) + " exceeds the limit " +
                    dims(limits.max_width, limits.max_height));
  }
  return true;
}

}  // namespace raymcl::service::detail
