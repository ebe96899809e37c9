// Pins the LCM fingerprints of the ecosystem types (docs/lcm_interface.md). A mismatch means a .lcm
// file's field order, names or types differ from the original: fix the .lcm, never these numbers.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <vector>

#include "bot_core/image_t.hpp"
#include "bot_core/images_t.hpp"
#include "bot_core/pose_t.hpp"
#include "fovis/update_t.hpp"
#include "kinect/depth_msg_t.hpp"
#include "kinect/frame_msg_t.hpp"
#include "kinect/image_msg_t.hpp"
#include "raymcl/estimate_t.hpp"
#include "raymcl/init_t.hpp"
#include "raymcl/particles_t.hpp"
#include "raymcl/status_t.hpp"

namespace {

template <class T>
std::uint64_t hash_of() {
  return static_cast<std::uint64_t>(T::getHash());
}

/// The first 8 bytes of an encoding, big-endian: the fingerprint as it travels.
template <class T>
std::uint64_t wire_hash(const T& msg) {
  std::vector<std::uint8_t> buf(static_cast<std::size_t>(msg.getEncodedSize()));
  EXPECT_EQ(msg.encode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
  std::uint64_t h = 0;
  for (int i = 0; i < 8; ++i) h = (h << 8) | buf[static_cast<std::size_t>(i)];
  return h;
}

TEST(LcmTypesHash, EcosystemFingerprints) {
  EXPECT_EQ(hash_of<kinect::frame_msg_t>(), 0xac3dd2c457d02257ULL);
  EXPECT_EQ(hash_of<kinect::depth_msg_t>(), 0x400db1119c176becULL);
  EXPECT_EQ(hash_of<kinect::image_msg_t>(), 0x03f81d11fd4126c6ULL);
  EXPECT_EQ(hash_of<bot_core::images_t>(), 0x20ba4f05e8f5e33aULL);
  EXPECT_EQ(hash_of<bot_core::image_t>(), 0x14739ffe13d5f5f0ULL);
  EXPECT_EQ(hash_of<bot_core::pose_t>(), 0x2e16efb052b0105eULL);
  EXPECT_EQ(hash_of<fovis::update_t>(), 0x192f35ef0625f2b7ULL);
}

TEST(LcmTypesHash, WireCarriesTheSameFingerprint) {
  EXPECT_EQ(wire_hash(kinect::frame_msg_t{}), hash_of<kinect::frame_msg_t>());
  EXPECT_EQ(wire_hash(bot_core::pose_t{}), hash_of<bot_core::pose_t>());
  EXPECT_EQ(wire_hash(fovis::update_t{}), hash_of<fovis::update_t>());
  EXPECT_EQ(wire_hash(raymcl::estimate_t{}), hash_of<raymcl::estimate_t>());
}

// raymcl's own types: distinct, and pinned so that an accidental edit is noticed (change these
// deliberately, together with every consumer, when a raymcl type is redesigned).
TEST(LcmTypesHash, RaymclFingerprints) {
  EXPECT_EQ(hash_of<raymcl::init_t>(), 0x6975eef000be1dadULL);
  EXPECT_EQ(hash_of<raymcl::estimate_t>(), 0x767415374dbad8daULL);
  EXPECT_EQ(hash_of<raymcl::particles_t>(), 0x1bfd6d04d0d1643dULL);
  EXPECT_EQ(hash_of<raymcl::status_t>(), 0x7effafdc77711076ULL);
}

TEST(LcmTypesHash, Constants) {
  EXPECT_EQ(kinect::depth_msg_t::DEPTH_MM, 5);
  EXPECT_EQ(kinect::depth_msg_t::DEPTH_11BIT, 0);
  EXPECT_EQ(kinect::depth_msg_t::COMPRESSION_ZLIB, 1);
  EXPECT_EQ(kinect::image_msg_t::VIDEO_RGB_JPEG, 100);
  EXPECT_EQ(bot_core::images_t::DEPTH_MM_ZIPPED, 6);
  EXPECT_EQ(bot_core::image_t::PIXEL_FORMAT_LE_GRAY16, 909199180);
  EXPECT_EQ(bot_core::image_t::PIXEL_FORMAT_INVALID, -2);
  EXPECT_EQ(fovis::update_t::ESTIMATE_VALID, 1);
  EXPECT_EQ(raymcl::init_t::GLOBAL, 1);
  EXPECT_EQ(raymcl::init_t::FRAME_CAMERA, 0);
  EXPECT_EQ(raymcl::init_t::FRAME_BODY, 1);
  EXPECT_EQ(raymcl::estimate_t::LOST, 3);
}

}  // namespace
