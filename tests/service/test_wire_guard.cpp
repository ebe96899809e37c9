// Pre-decode guards on raw LCM buffers (README.md "Programs": the daemon never dies of a message).
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "raymcl/service/wire_guard.hpp"

namespace {

using raymcl::service::check_wire;
using raymcl::service::Reason;
using raymcl::service::Rejection;
using raymcl::service::safe_decode;
using raymcl::service::WireLimits;

template <class T>
std::vector<std::uint8_t> encode(const T& msg) {
  std::vector<std::uint8_t> buf(static_cast<std::size_t>(msg.getEncodedSize()));
  EXPECT_EQ(msg.encode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
  return buf;
}

void put_be32(std::vector<std::uint8_t>& b, std::size_t at, std::int32_t v) {
  const auto u = static_cast<std::uint32_t>(v);
  b[at] = static_cast<std::uint8_t>(u >> 24);
  b[at + 1] = static_cast<std::uint8_t>(u >> 16);
  b[at + 2] = static_cast<std::uint8_t>(u >> 8);
  b[at + 3] = static_cast<std::uint8_t>(u);
}

kinect::frame_msg_t sample_frame() {
  kinect::frame_msg_t f{};
  f.timestamp = 42;
  f.image.timestamp = 42;
  f.image.width = 2;
  f.image.height = 1;
  f.image.image_data = {1, 2, 3, 4, 5, 6};
  f.image.image_data_nbytes = 6;
  f.depth.timestamp = 42;
  f.depth.width = 2;
  f.depth.height = 2;
  f.depth.depth_data = {10, 0, 20, 0, 30, 0, 40, 0};
  f.depth.depth_data_nbytes = 8;
  f.depth.depth_data_format = kinect::depth_msg_t::DEPTH_MM;
  f.depth.uncompressed_size = 8;
  f.raw_accel[0] = 3;
  f.accel[2] = 9.81;
  f.tilt_radians = 0.1;
  return f;
}

bot_core::images_t sample_images() {
  bot_core::images_t m{};
  m.utime = 7;
  m.n_images = 2;
  m.image_types = {bot_core::images_t::LEFT, bot_core::images_t::DEPTH_MM};
  m.images.resize(2);
  for (int i = 0; i < 2; ++i) {
    bot_core::image_t& im = m.images[static_cast<std::size_t>(i)];
    im.utime = 7;
    im.width = 2;
    im.height = 1;
    im.row_stride = 4;
    im.pixelformat = bot_core::image_t::PIXEL_FORMAT_INVALID;
    im.data = {1, 2, 3, static_cast<std::uint8_t>(i)};
    im.size = 4;
    bot_core::image_metadata_t md;
    md.key = "serial";
    md.value = {9, 8};
    md.n = 2;
    im.metadata = {md};
    im.nmetadata = 1;
  }
  return m;
}

raymcl::status_t sample_status() {
  raymcl::status_t s{};
  s.utime = 5;
  s.n_reasons = 2;
  s.reason = {"zlib", "stale"};
  s.reason_count = {3, 4};
  s.last_error = "KINECT_FRAME: zlib";
  return s;
}

raymcl::particles_t sample_particles() {
  raymcl::particles_t p{};
  p.n = 3;
  p.total_particles = 10;
  p.x = p.y = p.z = p.yaw = p.weight = {0.1f, 0.2f, 0.3f};
  return p;
}

/// Every strict prefix of a valid encoding is refused by the guard and by safe_decode, and
/// the full buffer decodes back to the same bytes.
template <class T>
void expect_every_truncation_rejected(const T& msg) {
  const auto buf = encode(msg);
  Rejection why;
  ASSERT_TRUE(check_wire<T>(buf.data(), buf.size(), {}, why)) << why.message;
  T back;
  ASSERT_TRUE(safe_decode(buf.data(), buf.size(), back, why)) << why.message;
  EXPECT_EQ(encode(back), buf);
  for (std::size_t n = 0; n < buf.size(); ++n) {
    // A fresh exact-size copy so that reading past `n` would be a real overrun (ASan).
    std::vector<std::uint8_t> cut(buf.begin(), buf.begin() + static_cast<long>(n));
    EXPECT_FALSE(check_wire<T>(cut.data(), cut.size(), {}, why)) << "prefix " << n;
    EXPECT_TRUE(why.reason == Reason::kTruncated || why.reason == Reason::kClaimedSize)
        << "prefix " << n << ": " << why.text();
    T out;
    Reason reason = Reason::kNone;
    EXPECT_FALSE(safe_decode(cut.data(), cut.size(), out, reason)) << "prefix " << n;
  }
}

TEST(WireGuard, TruncationAtEveryOffset) {
  expect_every_truncation_rejected(sample_frame());
  expect_every_truncation_rejected(sample_images());
  fovis::update_t u{};
  u.timestamp = 2;
  u.rotation[0] = 1;
  expect_every_truncation_rejected(u);
  raymcl::init_t init{};
  init.orientation[0] = 1;
  expect_every_truncation_rejected(init);
  expect_every_truncation_rejected(bot_core::pose_t{});
  expect_every_truncation_rejected(raymcl::estimate_t{});
  expect_every_truncation_rejected(sample_particles());
  expect_every_truncation_rejected(sample_status());
}

TEST(WireGuard, HugeClaimInSmallBuffer) {
  // kinect.frame_msg_t: hash, timestamp, image.timestamp, width, height, image_data_nbytes.
  auto buf = encode(sample_frame());
  buf.resize(100);
  const std::size_t nbytes_at = 8 + 8 + 8 + 2 + 2;
  put_be32(buf, nbytes_at, 0x7fffffff);
  Rejection why;
  EXPECT_FALSE(check_wire<kinect::frame_msg_t>(buf.data(), buf.size(), {}, why));
  EXPECT_EQ(why.reason, Reason::kClaimedSize);
  EXPECT_NE(why.message.find("image_data_nbytes"), std::string::npos) << why.message;
  kinect::frame_msg_t out;
  EXPECT_FALSE(safe_decode(buf.data(), buf.size(), out, why));
  EXPECT_EQ(why.reason, Reason::kClaimedSize);

  put_be32(buf, nbytes_at, -1);  // negative: a huge size_t in vector::resize
  EXPECT_FALSE(check_wire<kinect::frame_msg_t>(buf.data(), buf.size(), {}, why));
  EXPECT_EQ(why.reason, Reason::kClaimedSize);
}

TEST(WireGuard, HugeClaimsInImages) {
  const auto valid = encode(sample_images());
  Rejection why;
  // n_images right after hash + utime.
  auto buf = valid;
  buf.resize(100);
  put_be32(buf, 16, 0x7fffffff);
  EXPECT_FALSE(check_wire<bot_core::images_t>(buf.data(), buf.size(), {}, why));
  EXPECT_EQ(why.reason, Reason::kClaimedSize);
  // images[0].size: hash 8, utime 8, n_images 4, image_types 4, then image: utime 8, 4 ints 16.
  buf = valid;
  const std::size_t size_at = 8 + 8 + 4 + 2 * 2 + 8 + 4 * 4;
  put_be32(buf, size_at, 0x7fffffff);
  EXPECT_FALSE(check_wire<bot_core::images_t>(buf.data(), buf.size(), {}, why));
  EXPECT_EQ(why.reason, Reason::kClaimedSize);
  EXPECT_NE(why.message.find("images[0].size"), std::string::npos) << why.message;
  // images[0].nmetadata after its 4 data bytes; then the metadata key length.
  buf = valid;
  put_be32(buf, size_at + 4 + 4, 0x7fffffff);
  EXPECT_FALSE(check_wire<bot_core::images_t>(buf.data(), buf.size(), {}, why));
  EXPECT_EQ(why.reason, Reason::kClaimedSize);
  for (std::int32_t bad_key : {0, -5, 0x7fffffff}) {
    buf = valid;
    put_be32(buf, size_at + 4 + 4 + 4, bad_key);
    EXPECT_FALSE(check_wire<bot_core::images_t>(buf.data(), buf.size(), {}, why)) << bad_key;
    EXPECT_EQ(why.reason, Reason::kClaimedSize) << bad_key;
  }
}

TEST(WireGuard, CapsAreEnforced) {
  const auto buf = encode(sample_images());
  Rejection why;
  WireLimits small;
  small.max_array_bytes = 3;  // the payloads are 4 bytes
  EXPECT_FALSE(check_wire<bot_core::images_t>(buf.data(), buf.size(), small, why));
  EXPECT_EQ(why.reason, Reason::kTooLarge);
  small = {};
  small.max_images = 1;
  EXPECT_FALSE(check_wire<bot_core::images_t>(buf.data(), buf.size(), small, why));
  EXPECT_EQ(why.reason, Reason::kTooLarge);
  small = {};
  small.max_message_bytes = buf.size() - 1;
  EXPECT_FALSE(check_wire<bot_core::images_t>(buf.data(), buf.size(), small, why));
  EXPECT_EQ(why.reason, Reason::kTooLarge);
}

TEST(WireGuard, WrongHash) {
  fovis::update_t u{};
  const auto vo = encode(u);
  Rejection why;
  EXPECT_FALSE(check_wire<kinect::frame_msg_t>(vo.data(), vo.size(), {}, why));
  EXPECT_EQ(why.reason, Reason::kBadHash);
  raymcl::init_t init;
  EXPECT_FALSE(safe_decode(vo.data(), vo.size(), init, why));
  EXPECT_EQ(why.reason, Reason::kBadHash);
  auto frame = encode(sample_frame());
  frame[3] ^= 0x10;
  EXPECT_FALSE(check_wire<kinect::frame_msg_t>(frame.data(), frame.size(), {}, why));
  EXPECT_EQ(why.reason, Reason::kBadHash);
  EXPECT_FALSE(check_wire<kinect::frame_msg_t>(nullptr, 0, {}, why));
  EXPECT_EQ(why.reason, Reason::kTruncated);
}

TEST(WireGuard, TrailingBytesAllowed) {
  auto buf = encode(sample_frame());
  buf.push_back(0);
  kinect::frame_msg_t out;
  Rejection why;
  EXPECT_TRUE(safe_decode(buf.data(), buf.size(), out, why)) << why.message;
  EXPECT_EQ(out.depth.depth_data.size(), 8u);
}

// Deterministic mutation fuzz: whatever the guard lets through must decode without throwing,
// and what it refuses must carry a reason.
TEST(WireGuard, MutatedMessagesNeverCrash) {
  const auto valid = encode(sample_images());
  std::mt19937 rng(12345);
  int accepted = 0;
  for (int iter = 0; iter < 3000; ++iter) {
    auto buf = valid;
    const int flips = 1 + static_cast<int>(rng() % 4);
    for (int k = 0; k < flips; ++k) {
      const std::size_t at = 8 + rng() % (buf.size() - 8);  // keep the hash mostly intact
      buf[at] = static_cast<std::uint8_t>(rng());
    }
    if (rng() % 8 == 0) buf.resize(rng() % buf.size());
    bot_core::images_t out;
    Rejection why;
    if (safe_decode(buf.data(), buf.size(), out, why)) {
      ++accepted;
      EXPECT_EQ(out.images.size(), static_cast<std::size_t>(out.n_images));
    } else {
      EXPECT_NE(why.reason, Reason::kNone);
    }
  }
  EXPECT_GT(accepted, 0);
}

}  // namespace
