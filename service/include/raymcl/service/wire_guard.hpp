#pragma once
/// \file wire_guard.hpp
/// Pre-decode validation of raw LCM buffers: the daemon never dies of a message
/// (docs/lcm_interface.md).
///
/// lcm-gen's C++ `_decodeNoHash()` resizes each variable-length array to the length the message
/// *claims* before it checks that the buffer holds that many bytes (e.g. `data.resize(size)` in
/// bot_core::image_t), and a negative length becomes a huge size_t; a string length of 0 makes it
/// `assign(p, -1)`. So a 100-byte hostile message can make a decoder allocate gigabytes or throw.
/// check_wire<T>() walks the big-endian LCM layout of the raw buffer first — fingerprint, then
/// every fixed field and every claimed length — and refuses the message unless each length is
/// non-negative, fits in what is left of the buffer, and is under a configured cap.
#include <cstddef>
#include <cstdint>
#include <exception>
#include <limits>
#include <optional>
#include <string>

#include "bot_core/images_t.hpp"
#include "bot_core/pose_t.hpp"
#include "fovis/update_t.hpp"
#include "kinect/frame_msg_t.hpp"
#include "raymcl/estimate_t.hpp"
#include "raymcl/init_t.hpp"
#include "raymcl/particles_t.hpp"
#include "raymcl/service/rejection.hpp"
#include "raymcl/status_t.hpp"

namespace raymcl::service {

struct WireLimits {
  std::size_t max_message_bytes = 64u << 20;  ///< Whole encoded message (bytes); a 640×480
                                              ///< RGB + depth frame is ~1.5 MB uncompressed.
  std::int64_t max_array_bytes = 48 << 20;    ///< One byte array (an image payload), bytes.
  std::int32_t max_images = 16;               ///< bot_core.images_t n_images.
  std::int32_t max_metadata = 64;             ///< bot_core.image_t nmetadata.
  std::int32_t max_string_bytes = 1 << 16;    ///< One string, including its NUL.
  std::int32_t max_elements = 1 << 22;        ///< Any other variable array (particles, reasons).
};

/// The fingerprint of the encoded message in buf[0, len): its first 8 bytes, big-endian, as
/// T::getHash() gives it for a message of type T; nothing when len < 8. For channels that carry
/// more than one type (odometry inputs, rig cameras), to pick the type before check_wire.
std::optional<std::uint64_t> message_fingerprint(const void* buf, std::size_t len);

/// Validates the encoded message in buf[0, len) as type T. On failure returns false and sets
/// `why.reason` to one of kTruncated (ends inside a fixed field), kBadHash (fingerprint is not
/// T's), kClaimedSize (a length is negative or longer than the rest of the buffer), kTooLarge
/// (over a WireLimits cap) and `why.message` to e.g.
/// "bot_core.images_t.images[0].size claims 2147483647 bytes, 60 left".
/// Trailing bytes after the message are allowed (LCM ignores them).
/// Defined for kinect.frame_msg_t, bot_core.images_t, bot_core.pose_t, fovis.update_t and the
/// raymcl types; other types do not compile.
template <class T>
bool check_wire(const void* buf, std::size_t len, const WireLimits& limits,
                Rejection& why) = delete;

template <>
bool check_wire<kinect::frame_msg_t>(const void*, std::size_t, const WireLimits&, Rejection&);
template <>
bool check_wire<bot_core::images_t>(const void*, std::size_t, const WireLimits&, Rejection&);
template <>
bool check_wire<bot_core::pose_t>(const void*, std::size_t, const WireLimits&, Rejection&);
template <>
bool check_wire<fovis::update_t>(const void*, std::size_t, const WireLimits&, Rejection&);
template <>
bool check_wire<raymcl::init_t>(const void*, std::size_t, const WireLimits&, Rejection&);
template <>
bool check_wire<raymcl::estimate_t>(const void*, std::size_t, const WireLimits&, Rejection&);
template <>
bool check_wire<raymcl::particles_t>(const void*, std::size_t, const WireLimits&, Rejection&);
template <>
bool check_wire<raymcl::status_t>(const void*, std::size_t, const WireLimits&, Rejection&);

/// check_wire<T>() then T::decode(), with every exception caught. On failure `out` is
/// unspecified; an LCM decode failure after a passed check (should not happen) is kDecode.
template <class T>
bool safe_decode(const void* buf, std::size_t len, T& out, Rejection& why,
                 const WireLimits& limits = {}) noexcept {
  try {
    if (!check_wire<T>(buf, len, limits, why)) return false;
    // check_wire caps len at max_message_bytes; LCM's decode takes an int.
    if (len > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
      why = {Reason::kTooLarge, "message of " + std::to_string(len) + " bytes"};
      return false;
    }
    if (out.decode(buf, 0, static_cast<int>(len)) < 0) {
      why = {Reason::kDecode, std::string("LCM decode of ") + T::getTypeName() + " failed"};
      return false;
    }
    return true;
  } catch (const std::exception& e) {
    why.reason = Reason::kDecode;
    why.message = e.what();
  } catch (...) {
    why.reason = Reason::kDecode;
  }
  return false;
}

/// The same, reporting only the reason.
template <class T>
bool safe_decode(const void* buf, std::size_t len, T& out, Reason& reason) noexcept {
  Rejection why;
  const bool ok = safe_decode(buf, len, out, why);
  reason = why.reason;
  return ok;
}

}  // namespace raymcl::service
