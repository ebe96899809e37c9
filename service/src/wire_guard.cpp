#include "raymcl/service/wire_guard.hpp"

#include <cstdio>
#include <string>
#include <utility>

namespace raymcl::service {

std::optional<std::uint64_t> message_fingerprint(const void* buf, std::size_t len) {
  if (len < 8) return std::nullopt;
  const auto* bytes = static_cast<const std::uint8_t*>(buf);
  std::uint64_t fingerprint = 0;
  for (int i = 0; i < 8; ++i) fingerprint = (fingerprint << 8) | bytes[i];
  return fingerprint;
}
namespace {

/// Walks an LCM encoding: everything big-endian, arrays are their elements back to back with the
/// length in an earlier int field, strings are int32 length (including the NUL) + bytes.
class Walker {
 public:
  Walker(const void* buf, std::size_t len, const WireLimits& limits, Rejection& why)
      : p_(static_cast<const std::uint8_t*>(buf)), len_(len), limits_(limits), why_(why) {}

  std::size_t left() const { return len_ - pos_; }

  /// A fixed-size field (or fixed array) of `n` bytes.
  bool skip(std::size_t n, const std::string& field) {
    if (n > left()) {
      return fail(Reason::kTruncated, field + " needs " + std::to_string(n) + " bytes at offset " +
                                          std::to_string(pos_) + ", " + std::to_string(left()) +
                                          " left");
    }
    pos_ += n;
    return true;
  }

  bool read_i32(std::int32_t& v, const std::string& field) {
    if (4 > left()) return skip(4, field);
    const std::uint8_t* q = p_ + pos_;
    v = static_cast<std::int32_t>((std::uint32_t{q[0]} << 24) | (std::uint32_t{q[1]} << 16) |
                                  (std::uint32_t{q[2]} << 8) | std::uint32_t{q[3]});
    pos_ += 4;
    return true;
  }

  bool read_u64(std::uint64_t& v, const std::string& field) {
    if (8 > left()) return skip(8, field);
    v = 0;
    for (int i = 0; i < 8; ++i) v = (v << 8) | p_[pos_ + i];
    pos_ += 8;
    return true;
  }

  /// A count read from the message: non-negative, within `cap`, and — since each element takes
  /// at least `min_element_bytes` — not more than the rest of the buffer can hold.
  bool check_count(std::int64_t count, std::int64_t cap, std::size_t min_element_bytes,
                   const std::string& field) {
    if (count < 0) return fail(Reason::kClaimedSize, field + " claims " + std::to_string(count));
    if (min_element_bytes > 0 && static_cast<std::uint64_t>(count) > left() / min_element_bytes) {
      return fail(Reason::kClaimedSize, field + " claims " + std::to_string(count) + " × " +
                                            std::to_string(min_element_bytes) + " bytes, " +
                                            std::to_string(left()) + " left");
    }
    if (count > cap) {
      return fail(Reason::kTooLarge,
                  field + " claims " + std::to_string(count) + ", limit " + std::to_string(cap));
    }
    return true;
  }

  /// An array whose length is the int32 `count` read earlier, each element `element_bytes`.
  bool array(std::int32_t count, std::size_t element_bytes, std::int64_t cap,
             const std::string& field) {
    if (!check_count(count, cap, element_bytes, field)) return false;
    return skip(static_cast<std::size_t>(count) * element_bytes, field);
  }

  bool string(const std::string& field) {
    std::int32_t n = 0;
    if (!read_i32(n, field + " length")) return false;
    // LCM's length includes the NUL, so 0 is malformed (and makes the C++ decoder assign -1).
    if (n < 1) return fail(Reason::kClaimedSize, field + " length " + std::to_string(n) + " < 1");
    return array(n, 1, limits_.max_string_bytes, field);
  }

  /// The 8-byte fingerprint of T (the value of T::getHash(), docs/lcm_interface.md).
  bool hash(std::int64_t expected, const char* type) {
    std::uint64_t h = 0;
    if (!read_u64(h, std::string(type) + " fingerprint")) return false;
    if (h != static_cast<std::uint64_t>(expected)) {
      char buf[64];
      std::snprintf(buf, sizeof buf, " fingerprint 0x%016llx != 0x%016llx",
                    static_cast<unsigned long long>(h),
                    static_cast<unsigned long long>(static_cast<std::uint64_t>(expected)));
      return fail(Reason::kBadHash, std::string(type) + buf);
    }
    return true;
  }

  bool message_size(const char* type) {
    if (len_ > limits_.max_message_bytes) {
      return fail(Reason::kTooLarge, std::string(type) + " message of " + std::to_string(len_) +
                                         " bytes, limit " +
                                         std::to_string(limits_.max_message_bytes));
    }
    if (p_ == nullptr && len_ > 0)
      return fail(Reason::kTruncated, std::string(type) + " null buffer");
    return true;
  }

  const WireLimits& limits() const { return limits_; }

  bool fail(Reason reason, std::string message) {
    why_.reason = reason;
    why_.message = std::move(message);
    return false;
  }

 private:
  const std::uint8_t* p_;
  std::size_t len_;
  std::size_t pos_ = 0;
  const WireLimits& limits_;
  Rejection& why_;
};

// Layout walks, one per type, in the field order of lcmtypes/*.lcm (docs/lcm_interface.md).

bool walk_image_msg(Walker& w, const std::string& f) {
  std::int32_t n = 0;
  return w.skip(8 + 2 + 2, f + ".timestamp/width/height") &&
         w.read_i32(n, f + ".image_data_nbytes") &&
         w.array(n, 1, w.limits().max_array_bytes, f + ".image_data_nbytes") &&
         w.skip(1, f + ".image_data_format");
}

bool walk_depth_msg(Walker& w, const std::string& f) {
  std::int32_t n = 0;
  return w.skip(8 + 2 + 2, f + ".timestamp/width/height") &&
         w.read_i32(n, f + ".depth_data_nbytes") &&
         w.array(n, 1, w.limits().max_array_bytes, f + ".depth_data_nbytes") &&
         w.skip(1 + 1 + 4, f + ".depth_data_format/compression/uncompressed_size");
}

bool walk_frame_msg(Walker& w) {
  const std::string f = "kinect.frame_msg_t";
  return w.skip(8, f + ".timestamp") && walk_image_msg(w, f + ".image") &&
         walk_depth_msg(w, f + ".depth") &&
         w.skip(3 * 2 + 1 + 3 * 8 + 8 + 1 + 1, f + ".raw_accel..tilt_status");
}

bool walk_image_metadata(Walker& w, const std::string& f) {
  std::int32_t n = 0;
  return w.string(f + ".key") && w.read_i32(n, f + ".n") &&
         w.array(n, 1, w.limits().max_array_bytes, f + ".n");
}

/// Smallest encoding of one bot_core.image_t: 8 + 6·4 bytes with empty arrays.
constexpr std::size_t kMinImageBytes = 8 + 4 * 6;
/// Smallest encoding of one bot_core.image_metadata_t: string "" (4 + 1) + n.
constexpr std::size_t kMinMetadataBytes = 4 + 1 + 4;

bool walk_image(Walker& w, const std::string& f) {
  std::int32_t size = 0, nmeta = 0;
  if (!w.skip(8 + 4 * 4, f + ".utime..pixelformat") || !w.read_i32(size, f + ".size") ||
      !w.array(size, 1, w.limits().max_array_bytes, f + ".size") ||
      !w.read_i32(nmeta, f + ".nmetadata") ||
      !w.check_count(nmeta, w.limits().max_metadata, kMinMetadataBytes, f + ".nmetadata")) {
    return false;
  }
  for (std::int32_t i = 0; i < nmeta; ++i) {
    if (!walk_image_metadata(w, f + ".metadata[" + std::to_string(i) + "]")) return false;
  }
  return true;
}

bool walk_images(Walker& w) {
  const std::string f = "bot_core.images_t";
  std::int32_t n = 0;
  if (!w.skip(8, f + ".utime") || !w.read_i32(n, f + ".n_images") ||
      !w.check_count(n, w.limits().max_images, 2 + kMinImageBytes, f + ".n_images") ||
      !w.array(n, 2, w.limits().max_images, f + ".image_types")) {
    return false;
  }
  for (std::int32_t i = 0; i < n; ++i) {
    if (!walk_image(w, f + ".images[" + std::to_string(i) + "]")) return false;
  }
  return true;
}

bool walk_particles(Walker& w) {
  const std::string f = "raymcl.particles_t";
  std::int32_t n = 0;
  if (!w.skip(8 + 4, f + ".utime/total_particles") || !w.read_i32(n, f + ".n") ||
      !w.check_count(n, w.limits().max_elements, 5 * 4, f + ".n")) {
    return false;
  }
  return w.skip(static_cast<std::size_t>(n) * 5 * 4, f + ".x..weight");
}

bool walk_status(Walker& w) {
  const std::string f = "raymcl.status_t";
  std::int32_t n = 0;
  if (!w.skip(8 + 8 + 9 * 8, f + ".utime..messages_undecodable") ||
      !w.read_i32(n, f + ".n_reasons") ||
      !w.check_count(n, w.limits().max_elements, 5 + 8, f + ".n_reasons")) {
    return false;
  }
  for (std::int32_t i = 0; i < n; ++i) {
    if (!w.string(f + ".reason[" + std::to_string(i) + "]")) return false;
  }
  return w.skip(static_cast<std::size_t>(n) * 8, f + ".reason_count") &&
         w.string(f + ".last_error") &&
         w.skip(1 + 4 + 4 + 3 * 8, f + ".filter_status..frame_period_ms");
}

/// Types without variable-length fields: the size of a default instance is the size of all.
template <class T>
bool walk_fixed(Walker& w, const char* type) {
  const T sample{};
  const int body = sample.getEncodedSize() - 8;
  return w.skip(static_cast<std::size_t>(body), std::string(type) + " body");
}

template <class T, class Walk>
bool guard(const void* buf, std::size_t len, const WireLimits& limits, Rejection& why,
           const char* type, Walk&& walk) {
  Walker w(buf, len, limits, why);
  return w.message_size(type) && w.hash(T::getHash(), type) && walk(w);
}

}  // namespace

template <>
bool check_wire<kinect::frame_msg_t>(const void* buf, std::size_t len, const WireLimits& limits,
                                     Rejection& why) {
  return guard<kinect::frame_msg_t>(buf, len, limits, why, "kinect.frame_msg_t", walk_frame_msg);
}

template <>
bool check_wire<bot_core::images_t>(const void* buf, std::size_t len, const WireLimits& limits,
                                    Rejection& why) {
  return guard<bot_core::images_t>(buf, len, limits, why, "bot_core.images_t", walk_images);
}

template <>
bool check_wire<bot_core::pose_t>(const void* buf, std::size_t len, const WireLimits& limits,
                                  Rejection& why) {
  return guard<bot_core::pose_t>(buf, len, limits, why, "bot_core.pose_t", [](Walker& w) {
    return walk_fixed<bot_core::pose_t>(w, "bot_core.pose_t");
  });
}

template <>
bool check_wire<fovis::update_t>(const void* buf, std::size_t len, const WireLimits& limits,
                                 Rejection& why) {
  return guard<fovis::update_t>(buf, len, limits, why, "fovis.update_t", [](Walker& w) {
    return walk_fixed<fovis::update_t>(w, "fovis.update_t");
  });
}

template <>
bool check_wire<raymcl::init_t>(const void* buf, std::size_t len, const WireLimits& limits,
                                Rejection& why) {
  return guard<raymcl::init_t>(buf, len, limits, why, "raymcl.init_t", [](Walker& w) {
    return walk_fixed<raymcl::init_t>(w, "raymcl.init_t");
  });
}

template <>
bool check_wire<raymcl::estimate_t>(const void* buf, std::size_t len, const WireLimits& limits,
                                    Rejection& why) {
  return guard<raymcl::estimate_t>(buf, len, limits, why, "raymcl.estimate_t", [](Walker& w) {
    return walk_fixed<raymcl::estimate_t>(w, "raymcl.estimate_t");
  });
}

template <>
bool check_wire<raymcl::particles_t>(const void* buf, std::size_t len, const WireLimits& limits,
                                     Rejection& why) {
  return guard<raymcl::particles_t>(buf, len, limits, why, "raymcl.particles_t", walk_particles);
}

template <>
bool check_wire<raymcl::status_t>(const void* buf, std::size_t len, const WireLimits& limits,
                                  Rejection& why) {
  return guard<raymcl::status_t>(buf, len, limits, why, "raymcl.status_t", walk_status);
}

}  // namespace raymcl::service
