#include "raymcl/service/depth_decoder.hpp"

#include <zlib.h>

#include <array>
#include <cmath>
#include <cstring>
#include <exception>
#include <limits>
#include <string>
#include <vector>

#include "bot_core/image_t.hpp"
#include "bot_core/images_t.hpp"
#include "decode_checks.hpp"
#include "kinect/depth_msg_t.hpp"
#include "kinect/frame_msg_t.hpp"

namespace raymcl::service {
namespace {

using detail::fail;
using detail::where;

/// Width/height sanity shared by both message types.
bool check_dims(long long width, long long height, const DecodeLimits& limits,
                std::string_view channel, const char* type, Rejection& why) {
  const std::string image = where(channel, type);
  return detail::check_dims(width, height, limits, image + " width × height", image, why);
}

/// Inflates a zlib stream into at most `cap` bytes. Never allocates more than `cap`: input that
/// would inflate further (a zlib bomb, or a stream bigger than its claim) is refused.
/// Returns the number of bytes produced, or -1 with `message` set.
long long inflate_capped(const std::uint8_t* src, std::size_t src_len, std::size_t cap,
                         std::vector<std::uint8_t>& out, std::string& message) {
  out.resize(cap);
  z_stream zs{};
  if (inflateInit(&zs) != Z_OK) {
    message = "inflateInit failed";
    return -1;
  }
  // zlib's avail_in/avail_out are 32-bit; our caps (4096² × 2 bytes) fit, larger is refused.
  if (src_len > std::numeric_limits<uInt>::max() || cap > std::numeric_limits<uInt>::max()) {
    inflateEnd(&zs);
    message = "buffer too large for zlib";
    return -1;
  }
  zs.next_in = const_cast<Bytef*>(src);
  zs.avail_in = static_cast<uInt>(src_len);
  zs.next_out = out.data();
  zs.avail_out = static_cast<uInt>(cap);
  int rc = inflate(&zs, Z_FINISH);
  long long produced = static_cast<long long>(cap - zs.avail_out);
  if (rc == Z_STREAM_END) {
    inflateEnd(&zs);
    return produced;
  }
  if ((rc == Z_BUF_ERROR || rc == Z_OK) && zs.avail_out == 0) {
    // Output full but no stream end yet: probe one more byte to tell "exactly full, end marker
    // still pending" from "more data than claimed" (a bomb) and from "truncated".
    std::uint8_t probe = 0;
    zs.next_out = &probe;
    zs.avail_out = 1;
    rc = inflate(&zs, Z_FINISH);
    const bool more = zs.avail_out == 0;
    inflateEnd(&zs);
    if (more) {
      message = "stream inflates beyond the claimed " + std::to_string(cap) + " bytes";
      return -1;
    }
    if (rc == Z_STREAM_END) return produced;
    message = rc == Z_BUF_ERROR ? "stream truncated after " + std::to_string(produced) + " bytes"
                                : std::string("corrupt stream (") + zError(rc) + ")";
    return -1;
  }
  inflateEnd(&zs);
  if (rc == Z_BUF_ERROR || rc == Z_OK) {
    message = "stream truncated after " + std::to_string(produced) + " bytes";
  } else {
    message = std::string("corrupt stream (") + (zs.msg ? zs.msg : zError(rc)) + ")";
  }
  return -1;
}

/// Little-endian uint16 pixels (docs/frames.md "Units and encodings"), packed rows of `width`
/// pixels `stride` bytes apart.
void unpack_le16(const std::uint8_t* src, int width, int height, std::size_t stride,
                 bool big_endian, std::vector<std::uint16_t>& out) {
  out.resize(static_cast<std::size_t>(width) * height);
  for (int v = 0; v < height; ++v) {
    const std::uint8_t* row = src + static_cast<std::size_t>(v) * stride;
    std::uint16_t* dst = out.data() + static_cast<std::size_t>(v) * width;
    for (int u = 0; u < width; ++u) {
      const std::uint8_t b0 = row[2 * u], b1 = row[2 * u + 1];
      dst[u] = big_endian ? static_cast<std::uint16_t>((b0 << 8) | b1)
                          : static_cast<std::uint16_t>(b0 | (b1 << 8));
    }
  }
}

/// The frame size against the intrinsics, before anything is unpacked or inflated.
bool check_rule(int w, int h, const FrameSizeRule& rule, std::string_view channel, Rejection& why) {
  if (auto problem = rule.check(w, h, channel)) {
    why = std::move(*problem);
    return false;
  }
  return true;
}

bool decode_kinect(const kinect::frame_msg_t& frame, DepthImage& out, Rejection& why,
                   const DecodeLimits& limits, std::string_view channel,
                   const FrameSizeRule& rule) {
  const kinect::depth_msg_t& d = frame.depth;
  if (!check_dims(d.width, d.height, limits, channel, "kinect.depth_msg_t", why)) return false;
  const int w = d.width, h = d.height;
  if (!check_rule(w, h, rule, channel, why)) return false;
  const std::size_t expected = static_cast<std::size_t>(w) * h * 2;

  const bool is_mm =
      d.depth_data_format == kinect::depth_msg_t::DEPTH_MM ||
      (limits.accept_registered && d.depth_data_format == kinect::depth_msg_t::DEPTH_REGISTERED);
  const bool is_11bit = d.depth_data_format == kinect::depth_msg_t::DEPTH_11BIT;
  if (!is_mm && !is_11bit) {
    return fail(why, Reason::kBadFormat,
                where(channel, "kinect.depth_msg_t.depth_data_format") + " " +
                    std::to_string(static_cast<int>(d.depth_data_format)) +
                    " is not supported (DEPTH_MM 5 or DEPTH_11BIT 0)");
  }
  // A message built in-process (not decoded) could disagree with its own length field.
  if (d.depth_data_nbytes < 0 ||
      static_cast<std::size_t>(d.depth_data_nbytes) != d.depth_data.size()) {
    return fail(why, Reason::kBadSize,
                where(channel, "kinect.depth_msg_t.depth_data_nbytes") + " " +
                    std::to_string(d.depth_data_nbytes) + " != payload " +
                    std::to_string(d.depth_data.size()) + " bytes");
  }

  const std::uint8_t* pixels = nullptr;
  std::vector<std::uint8_t> inflated;
  if (d.compression == kinect::depth_msg_t::COMPRESSION_NONE) {
    if (d.depth_data.size() != expected) {
      return fail(why, Reason::kBadSize,
                  where(channel, "kinect.depth_msg_t.depth_data_nbytes") + " " +
                      std::to_string(d.depth_data.size()) +
                      " != width·height·2 = " + std::to_string(expected));
    }
    pixels = d.depth_data.data();
  } else if (d.compression == kinect::depth_msg_t::COMPRESSION_ZLIB) {
    // The claim is checked before inflating, so the output buffer is bounded by the image size.
    if (d.uncompressed_size < 0 || static_cast<std::size_t>(d.uncompressed_size) != expected) {
      return fail(why, Reason::kBadSize,
                  where(channel, "kinect.depth_msg_t.uncompressed_size") + " " +
                      std::to_string(d.uncompressed_size) +
                      " != width·height·2 = " + std::to_string(expected));
    }
    std::string msg;
    const long long n =
        inflate_capped(d.depth_data.data(), d.depth_data.size(), expected, inflated, msg);
    if (n < 0) {
      return fail(why, Reason::kZlib, where(channel, "kinect.depth_msg_t.depth_data") + " " + msg);
    }
    if (static_cast<std::size_t>(n) != expected) {
      return fail(why, Reason::kZlib,
                  where(channel, "kinect.depth_msg_t.depth_data") + " inflated to " +
                      std::to_string(n) + " bytes, uncompressed_size claims " +
                      std::to_string(expected));
    }
    pixels = inflated.data();
  } else {
    return fail(why, Reason::kBadCompression,
                where(channel, "kinect.depth_msg_t.compression") + " " +
                    std::to_string(static_cast<int>(d.compression)) +
                    " is not supported (NONE 0 or ZLIB 1)");
  }

  out.utime = frame.timestamp;
  out.width = w;
  out.height = h;
  unpack_le16(pixels, w, h, static_cast<std::size_t>(w) * 2, false, out.depth_mm);
  if (is_11bit) {
    std::array<std::uint16_t, 2048> table{};
    for (std::size_t raw = 0; raw < table.size(); ++raw) {
      table[raw] = disparity_to_mm(static_cast<std::uint16_t>(raw), limits.disparity);
    }
    for (std::uint16_t& px : out.depth_mm) px = px < table.size() ? table[px] : 0;
  }
  return true;
}

bool decode_images(const bot_core::images_t& msg, DepthImage& out, Rejection& why,
                   const DecodeLimits& limits, std::string_view channel,
                   const FrameSizeRule& rule) {
  if (msg.n_images < 0 || static_cast<std::size_t>(msg.n_images) != msg.image_types.size() ||
      static_cast<std::size_t>(msg.n_images) != msg.images.size()) {
    return fail(why, Reason::kBadSize,
                where(channel, "bot_core.images_t.n_images") + " " + std::to_string(msg.n_images) +
                    " disagrees with image_types[" + std::to_string(msg.image_types.size()) +
                    "] / images[" + std::to_string(msg.images.size()) + "]");
  }
  int index = -1;
  for (int i = 0; i < msg.n_images; ++i) {
    const int16_t t = msg.image_types[static_cast<std::size_t>(i)];
    if (t == bot_core::images_t::DEPTH_MM || t == bot_core::images_t::DEPTH_MM_ZIPPED) {
      index = i;
      break;
    }
  }
  if (index < 0) {
    return fail(why, Reason::kNoDepthImage,
                where(channel, "bot_core.images_t.image_types") +
                    " has no DEPTH_MM (4) or DEPTH_MM_ZIPPED (6) image among " +
                    std::to_string(msg.n_images));
  }
  const bool zipped =
      msg.image_types[static_cast<std::size_t>(index)] == bot_core::images_t::DEPTH_MM_ZIPPED;
  const bot_core::image_t& img = msg.images[static_cast<std::size_t>(index)];
  const std::string field = "bot_core.images_t.images[" + std::to_string(index) + "]";

  if (!check_dims(img.width, img.height, limits, channel, field.c_str(), why)) return false;
  const int w = img.width, h = img.height;
  if (!check_rule(w, h, rule, channel, why)) return false;

  bool big_endian = false;
  switch (img.pixelformat) {
    case bot_core::image_t::PIXEL_FORMAT_INVALID:
    case bot_core::image_t::PIXEL_FORMAT_ANY:
    case bot_core::image_t::PIXEL_FORMAT_LE_GRAY16:
      break;
    case bot_core::image_t::PIXEL_FORMAT_BE_GRAY16:
      big_endian = true;
      break;
    default:
      return fail(why, Reason::kBadFormat,
                  where(channel, (field + ".pixelformat").c_str()) + " " +
                      std::to_string(img.pixelformat) +
                      " is not a 16-bit depth format (INVALID, LE_GRAY16, BE_GRAY16)");
  }

  const std::size_t packed_row = static_cast<std::size_t>(w) * 2;
  if (img.row_stride != 0 &&
      (img.row_stride < 0 || static_cast<std::size_t>(img.row_stride) < packed_row)) {
    return fail(why, Reason::kBadSize,
                where(channel, (field + ".row_stride").c_str()) + " " +
                    std::to_string(img.row_stride) + " < width·2 = " + std::to_string(packed_row));
  }
  const std::size_t stride =
      img.row_stride == 0 ? packed_row : static_cast<std::size_t>(img.row_stride);
  const std::size_t full = stride * static_cast<std::size_t>(h);
  const std::size_t minimal = stride * static_cast<std::size_t>(h - 1) + packed_row;
  // A huge row_stride on a thin image must not buy a huge inflate buffer.
  const std::size_t max_bytes =
      static_cast<std::size_t>(limits.max_width) * static_cast<std::size_t>(limits.max_height) * 2;
  if (full > max_bytes) {
    return fail(why, Reason::kOversized,
                where(channel, (field + ".row_stride").c_str()) + " " + std::to_string(stride) +
                    " × height " + std::to_string(h) + " exceeds the limit of " +
                    std::to_string(max_bytes) + " bytes");
  }

  if (img.size < 0 || static_cast<std::size_t>(img.size) != img.data.size()) {
    return fail(why, Reason::kBadSize,
                where(channel, (field + ".size").c_str()) + " " + std::to_string(img.size) +
                    " != data " + std::to_string(img.data.size()) + " bytes");
  }

  const std::uint8_t* pixels = nullptr;
  std::size_t have = 0;
  std::vector<std::uint8_t> inflated;
  if (zipped) {
    // images_t carries no uncompressed size: the image geometry is the claim, and the cap.
    std::string m;
    const long long n = inflate_capped(img.data.data(), img.data.size(), full, inflated, m);
    if (n < 0) return fail(why, Reason::kZlib, where(channel, (field + ".data").c_str()) + " " + m);
    pixels = inflated.data();
    have = static_cast<std::size_t>(n);
  } else {
    pixels = img.data.data();
    have = img.data.size();
  }
  if (have != full && have != minimal) {
    return fail(why, zipped ? Reason::kZlib : Reason::kBadSize,
                where(channel, (field + ".data").c_str()) +
                    std::string(zipped ? " inflated to " : " has ") + std::to_string(have) +
                    " bytes, expected row_stride·height = " + std::to_string(full));
  }

  out.utime = msg.utime != 0 ? msg.utime : img.utime;
  out.width = w;
  out.height = h;
  unpack_le16(pixels, w, h, stride, big_endian, out.depth_mm);
  return true;
}

}  // namespace

std::uint16_t disparity_to_mm(std::uint16_t raw, const KinectDisparityParams& params) noexcept {
  if (raw >= params.invalid) return 0;
  const double denom = params.offset - static_cast<double>(raw);
  if (!(denom > 0.0)) return 0;
  const double mm = 8.0 * params.fx * params.baseline_m / denom * 1000.0;
  if (!std::isfinite(mm) || mm < 0.5 || mm > 65535.0) return 0;
  return static_cast<std::uint16_t>(std::lround(mm));
}

bool decode_depth(const kinect::frame_msg_t& msg, DepthImage& out, Rejection& why,
                  const DecodeLimits& limits, std::string_view channel,
                  const FrameSizeRule& rule) noexcept {
  try {
    return decode_kinect(msg, out, why, limits, channel, rule);
  } catch (const std::exception& e) {  // bad_alloc: report, never crash the daemon
    why.reason = Reason::kInternal;
    why.message = std::string(channel) + ": kinect.frame_msg_t decode failed: " + e.what();
    return false;
  } catch (...) {
    why.reason = Reason::kInternal;
    return false;
  }
}

bool decode_depth(const bot_core::images_t& msg, DepthImage& out, Rejection& why,
                  const DecodeLimits& limits, std::string_view channel,
                  const FrameSizeRule& rule) noexcept {
  try {
    return decode_images(msg, out, why, limits, channel, rule);
  } catch (const std::exception& e) {
    why.reason = Reason::kInternal;
    why.message = std::string(channel) + ": bot_core.images_t decode failed: " + e.what();
    return false;
  } catch (...) {
    why.reason = Reason::kInternal;
    return false;
  }
}

}  // namespace raymcl::service
