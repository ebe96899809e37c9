// The Localizer in process: the one owner of the service's bookkeeping. Every input is counted
// under its reason (reason.hpp), frames_received = processed + dropped + rejected, messages say
// what went wrong, frames of another resolution are scaled, and VO absence is timed on the
// input's clock.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "localizer_test_support.hpp"
#include "raymcl/init_t.hpp"
#include "raymcl/service/bus_decoder.hpp"
#include "raymcl/service/localizer.hpp"

using namespace raymcl;
using namespace raymcl::service;
using raymcl::test::flat_frame;
using raymcl::test::room_config;
using raymcl::test::vo_update;

namespace {

void expect_frames_balance(const ServiceStats& s) {
  EXPECT_EQ(s.frames_received, s.frames_processed + s.frames_dropped + s.frames_rejected);
}

const std::string kFrame = "KINECT_FRAME";

/// accept() then process_frame(), as a scheduler would.
std::optional<LocalizerOutput> feed(Localizer& loc, DepthImage image, std::int64_t clock) {
  auto frame = loc.accept(kFrame, BusInput{std::move(image)}, clock);
  if (!frame) return std::nullopt;
  return loc.process_frame(*frame);
}

TEST(Localizer, CountsEveryFrameUnderItsReason) {
  Localizer loc(room_config());
  std::vector<std::string> notes;
  loc.set_note_sink([&](const std::string& n) { notes.push_back(n); });
  const std::int64_t t0 = 1000000;
  EXPECT_TRUE(feed(loc, flat_frame(t0, 64, 48, 1500), t0));
  EXPECT_TRUE(feed(loc, flat_frame(t0 + 100000, 64, 48, 1500), t0 + 100000));
  // No return at all: rejected before it can displace a good frame.
  EXPECT_FALSE(feed(loc, flat_frame(t0 + 150000, 64, 48, 0), t0 + 150000));
  // Another aspect ratio: wrong_size, with the sizes in the message.
  EXPECT_FALSE(feed(loc, flat_frame(t0 + 160000, 100, 100, 1500), t0 + 160000));
  // The same time again, then an older one.
  EXPECT_FALSE(feed(loc, flat_frame(t0 + 100000, 64, 48, 1500), t0 + 170000));
  EXPECT_FALSE(feed(loc, flat_frame(t0 + 50000, 64, 48, 1500), t0 + 180000));
  // A good frame the scheduler drops.
  loc.drop_frame(Reason::kSuperseded, t0 + 200000);
  EXPECT_TRUE(feed(loc, flat_frame(t0 + 300000, 64, 48, 1500), t0 + 300000));

  const ServiceStats& s = loc.stats();
  EXPECT_EQ(s.frames_received, 8);
  EXPECT_EQ(s.frames_processed, 3);
  EXPECT_EQ(s.frames_rejected, 4);
  EXPECT_EQ(s.frames_dropped, 1);
  expect_frames_balance(s);
  EXPECT_EQ(s.messages_undecodable, 0);
  EXPECT_EQ(s.reasons.count(Reason::kNoValidDepth), 1);
  EXPECT_EQ(s.reasons.count(Reason::kWrongSize), 1);
  EXPECT_EQ(s.reasons.count(Reason::kDuplicateFrame), 1);
  EXPECT_EQ(s.reasons.count(Reason::kTimeBackwards), 1);
  EXPECT_EQ(s.reasons.count(Reason::kSuperseded), 1);
  EXPECT_EQ(s.reasons.total(), 5);
  EXPECT_EQ(s.last_message[static_cast<std::size_t>(Reason::kWrongSize)],
            "KINECT_FRAME: depth frame is 100x100, intrinsics say 64x48 (another aspect ratio)");
  EXPECT_EQ(s.last_message[static_cast<std::size_t>(Reason::kTimeBackwards)],
            "depth frame at 1050000 us is not after 1100000 us");
  // last_error is the latest fault; a superseded frame is no fault.
  EXPECT_EQ(s.last_error, "depth frame at 1050000 us is not after 1100000 us");
  // Input frame intervals: the processed and the dropped frames, in time order (ms).
  EXPECT_EQ(s.frame_period_ms.size(), 3u);
  EXPECT_DOUBLE_EQ(s.frame_period_ms.median(), 100.0);
  EXPECT_EQ(s.step_ms.size(), 3u);
  EXPECT_TRUE(notes.empty());
}

TEST(Localizer, UndecodableMessagesAndOversizedFramesAreToldApart) {
  const LocalizerConfig config = room_config();
  Localizer loc(config);
  const BusDecoder decoder(config);
  const std::int64_t t = 5000000;
  const auto good = test::frame_bytes(flat_frame(t, 64, 48, 1500));
  // Cut in half: undecodable, no frame was received.
  const std::vector<std::uint8_t> cut(good.begin(), good.begin() + good.size() / 2);
  loc.accept(kFrame, decoder.decode(kFrame, cut.data(), cut.size()), t);
  EXPECT_EQ(loc.stats().messages_undecodable, 1);
  EXPECT_EQ(loc.stats().frames_received, 0);
  // A VO message of the wrong type: undecodable, and a rejected VO update.
  loc.accept("KINECT_REL_ODOMETRY", decoder.decode("KINECT_REL_ODOMETRY", good.data(), good.size()),
             t);
  EXPECT_EQ(loc.stats().messages_undecodable, 2);
  EXPECT_EQ(loc.stats().odometry_rejected, 1);
  EXPECT_EQ(loc.stats().reasons.count(Reason::kBadHash), 1);
  // Wider than decode.max_width: a frame rejected by size, not an undecodable message.
  kinect::frame_msg_t wide = service::encode_kinect_frame(
      t, 4100, 3, std::vector<std::uint16_t>(4100 * 3, 1500).data(), nullptr);
  const auto wide_bytes = test::encoded(wide);
  loc.accept(kFrame, decoder.decode(kFrame, wide_bytes.data(), wide_bytes.size()), t);
  const ServiceStats& s = loc.stats();
  EXPECT_EQ(s.messages_undecodable, 2);
  EXPECT_EQ(s.frames_received, 1);
  EXPECT_EQ(s.frames_rejected, 1);
  EXPECT_EQ(s.reasons.count(Reason::kOversized), 1);
  EXPECT_EQ(s.last_error, "KINECT_FRAME: kinect.depth_msg_t 4100×3 exceeds the limit 4096×4096");
  expect_frames_balance(s);
}

// The size of a compressed frame is compared with the intrinsics before its payload is
// inflated: a payload that is not zlib at all is refused as wrong_size, not as zlib.
TEST(Localizer, CompressedFrameOfAnotherAspectIsRefusedBeforeInflating) {
  const LocalizerConfig config = room_config();
  const BusDecoder decoder(config);
  kinect::frame_msg_t f = service::encode_kinect_frame(
      1, 64, 48, std::vector<std::uint16_t>(64 * 48, 1500).data(), nullptr);
  f.depth.width = 4000;
  f.depth.height = 4000;
  f.depth.uncompressed_size = 4000 * 4000 * 2;  // 32 MB, were it inflated
  f.depth.depth_data.assign(1000, 0x5a);        // and not a zlib stream
  f.depth.depth_data_nbytes = 1000;
  const auto bytes = test::encoded(f);
  const BusInput input = decoder.decode(kFrame, bytes.data(), bytes.size());
  const auto* why = std::get_if<Rejection>(&input);
  ASSERT_NE(why, nullptr);
  EXPECT_EQ(why->reason, Reason::kWrongSize);
  EXPECT_EQ(why->message,
            "KINECT_FRAME: depth frame is 4000x4000, intrinsics say 64x48 (another aspect ratio)");
  // The same garbage at the intrinsics' size is inflated, and refused for what it is.
  f.depth.width = 64;
  f.depth.height = 48;
  f.depth.uncompressed_size = 64 * 48 * 2;
  const auto same_size = test::encoded(f);
  const BusInput inflated = decoder.decode(kFrame, same_size.data(), same_size.size());
  ASSERT_TRUE(std::holds_alternative<Rejection>(inflated));
  EXPECT_EQ(std::get<Rejection>(inflated).reason, Reason::kZlib);
}

TEST(Localizer, NothingProcessedSaysWhy) {
  LocalizerConfig config = room_config();
  config.intrinsics = Intrinsics{320, 180, 262.5, 262.5, 159.5, 89.5};
  Localizer loc(config);
  for (int i = 0; i < 3; ++i) feed(loc, flat_frame(1000000 + i * 33333, 640, 480, 1500), i);
  EXPECT_EQ(nothing_processed(loc.stats()),
            "0 frames processed: 3 received, 3 rejected: wrong_size: KINECT_FRAME: depth frame is "
            "640x480, intrinsics say 320x180 (another aspect ratio)");
  feed(loc, flat_frame(2000000, 320, 180, 1500), 4);
  EXPECT_FALSE(nothing_processed(loc.stats()).has_value());
  EXPECT_EQ(frames_summary(loc.stats()), "1 frames processed (4 received, 3 rejected, 0 dropped)");
}

TEST(Localizer, WithoutInitialisationFramesAreDroppedAndSaySo) {
  LocalizerConfig config = room_config();
  config.init.mode = InitMode::kNone;
  Localizer loc(config);
  EXPECT_FALSE(feed(loc, flat_frame(1000, 64, 48, 1500), 0));
  EXPECT_FALSE(feed(loc, flat_frame(2000, 64, 48, 1500), 0));
  EXPECT_EQ(loc.stats().frames_dropped, 2);
  EXPECT_EQ(loc.stats().reasons.count(Reason::kNotInitialized), 2);
  EXPECT_EQ(loc.stats().last_error, "");     // Waiting for an init is no fault ...
  EXPECT_EQ(nothing_processed(loc.stats()),  // ... but a run that never gets one fails.
            "0 frames processed: 2 received, 2 dropped: not_initialized: no initial pose: give "
            "--init-pose, --init-tum or --init-global (init.mode), or send RAYMCL_INIT");
}

TEST(Localizer, InitRequestsAreCheckedFieldByField) {
  Localizer loc(room_config());
  std::vector<std::string> notes;
  loc.set_note_sink([&](const std::string& n) { notes.push_back(n); });
  raymcl::init_t init{};
  init.mode = raymcl::init_t::POSE;
  init.pose_frame = raymcl::init_t::FRAME_CAMERA;
  init.orientation[0] = 1.0;
  init.particles = -1;
  EXPECT_FALSE(loc.accept_init(init));
  init.particles = 0;
  init.sigma[2] = -1.0;
  EXPECT_FALSE(loc.accept_init(init));
  init.sigma[2] = 0.0;
  init.mode = 7;
  EXPECT_FALSE(loc.accept_init(init));
  init.mode = raymcl::init_t::GLOBAL;
  EXPECT_TRUE(loc.accept_init(init));
  const ServiceStats& s = loc.stats();
  EXPECT_EQ(s.init_received, 4);
  EXPECT_EQ(s.init_rejected, 3);
  EXPECT_EQ(s.reasons.count(Reason::kBadInit), 3);
  EXPECT_EQ(s.last_error, "RAYMCL_INIT: unknown mode 7");
  EXPECT_EQ(s.last_message[static_cast<std::size_t>(Reason::kBadInit)],
            "RAYMCL_INIT: unknown mode 7");
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_EQ(notes[0].rfind("RAYMCL_INIT: global initialisation, ", 0), 0u) << notes[0];
  EXPECT_EQ(loc.filter().particles().size(),
            static_cast<std::size_t>(loc.filter().global_particle_count()));
}

TEST(Localizer, OdometryIsCountedAndAFrameNeedNotWaitForVoThatHasSpoken) {
  Localizer loc(room_config());
  const std::int64_t t0 = 1000000, t1 = 1100000;
  ASSERT_TRUE(feed(loc, flat_frame(t0, 64, 48, 1500), t0));
  EXPECT_FALSE(loc.odometry_ready(t1));
  fovis::update_t nan = vo_update(t0, t1);
  nan.translation[0] = NAN;
  loc.accept_odometry(nan, t1);
  EXPECT_FALSE(loc.odometry_ready(t1));  // A rejected update says nothing.
  // The VO has no estimate for (t0, t1]: the frame need not wait for one.
  loc.accept_odometry(vo_update(t0, t1, 0.0, fovis::update_t::ESTIMATE_INSUFFICIENT_FEATURES), t1);
  EXPECT_TRUE(loc.odometry_ready(t1));
  const ServiceStats& s = loc.stats();
  EXPECT_EQ(s.odometry_received, 2);
  EXPECT_EQ(s.odometry_rejected, 1);
  EXPECT_EQ(s.reasons.count(Reason::kNonFinite), 1);
  EXPECT_EQ(s.last_error, "fovis.update_t (1000000, 1100000] translation is not finite");
  const auto out = feed(loc, flat_frame(t1, 64, 48, 1500), t1);
  ASSERT_TRUE(out);
  EXPECT_FALSE(out->estimate.odometry_used);
  // A valid update covering the next interval is used.
  const std::int64_t t2 = 1200000;
  loc.accept_odometry(vo_update(t1, t2, 0.05), t2);
  EXPECT_TRUE(loc.odometry_ready(t2));
  const auto used = feed(loc, flat_frame(t2, 64, 48, 1500), t2);
  ASSERT_TRUE(used);
  EXPECT_TRUE(used->estimate.odometry_used);
}

TEST(Localizer, VoAbsenceIsTimedOnTheInputClock) {
  LocalizerConfig config = room_config();
  config.publish.odometry_absent_s = 1.0;
  Localizer loc(config);
  std::vector<std::string> notes;
  loc.set_note_sink([&](const std::string& n) { notes.push_back(n); });
  EXPECT_FALSE(loc.odometry_absent(0));  // No input yet: nothing is known.
  feed(loc, flat_frame(100, 64, 48, 1500), 0);
  EXPECT_FALSE(loc.odometry_absent(999999));
  EXPECT_TRUE(loc.odometry_absent(1000000));
  EXPECT_TRUE(notes.empty());
  feed(loc, flat_frame(1000100, 64, 48, 1500), 1000000);  // The first frame that finds VO gone.
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_EQ(notes[0],
            "no VO on KINECT_REL_ODOMETRY for 1 s (lcm.odometry_absent_s): frames are processed "
            "without waiting for it, predicted at constant velocity");
  loc.accept_odometry(vo_update(1000100, 1500100), 1500000);  // VO is back ...
  EXPECT_FALSE(loc.odometry_absent(1500000));
  ASSERT_EQ(notes.size(), 2u);
  EXPECT_EQ(
      notes[1],
      "VO on KINECT_REL_ODOMETRY again: frames wait up to 0.05 s for it (lcm.odometry_wait_s)");
  EXPECT_FALSE(loc.odometry_absent(2499999));  // ... until it is quiet again for 1 s.
  EXPECT_TRUE(loc.odometry_absent(2500000));
}

TEST(Localizer, GapsInTheFrameTimesCountMissingFrames) {
  Localizer loc(room_config());
  std::int64_t t = 1000000;
  for (int i = 0; i < 10; ++i, t += 33333) feed(loc, flat_frame(t, 64, 48, 1500), t);
  EXPECT_EQ(loc.stats().reasons.count(Reason::kInputGap), 0);
  t += 3 * 33333;  // Three frames never arrived.
  feed(loc, flat_frame(t, 64, 48, 1500), t);
  EXPECT_EQ(loc.stats().reasons.count(Reason::kInputGap), 3);
  t += 5000000;  // A pause of the camera, not a loss.
  feed(loc, flat_frame(t, 64, 48, 1500), t);
  EXPECT_EQ(loc.stats().reasons.count(Reason::kInputGap), 3);
  // Lost frames were never received: the frame counters hold only what came.
  EXPECT_EQ(loc.stats().frames_received, 12);
  expect_frames_balance(loc.stats());
}

// Intrinsics for 64×48 and frames of 128×96 (the same camera at twice the resolution): the
// intrinsics are scaled, with a note. With a one-pixel decimation window the decimated image of
// a 2×2-upsampled frame is that of the original, so the two runs must agree exactly.
TEST(Localizer, FramesOfAnotherResolutionOfTheSameCameraAreScaled) {
  LocalizerConfig config = room_config();
  config.decimation.window = 1;
  Localizer small(config), large(config);
  std::vector<std::string> notes;
  large.set_note_sink([&](const std::string& n) { notes.push_back(n); });
  for (int i = 0; i < 5; ++i) {
    const std::int64_t t = 1000000 + i * 100000;
    const DepthImage image =
        test::rendered_frame(small.map(), config.intrinsics, test::room_camera(0.05 * i), t);
    DepthImage twice = flat_frame(t, 128, 96, 0);
    for (int v = 0; v < 96; ++v)
      for (int u = 0; u < 128; ++u) twice.depth_mm[v * 128 + u] = image.at(u / 2, v / 2);
    const auto a = feed(small, image, t);
    const auto b = feed(large, twice, t);
    ASSERT_TRUE(a && b) << i;
    EXPECT_EQ(a->T_map_body.matrix(), b->T_map_body.matrix()) << i;
    EXPECT_EQ(a->estimate.valid_pixels, b->estimate.valid_pixels) << i;
  }
  const Intrinsics& k = large.frame_intrinsics();
  EXPECT_EQ(k.width, 128);
  EXPECT_EQ(k.height, 96);
  EXPECT_DOUBLE_EQ(k.fx, 105.0);
  EXPECT_DOUBLE_EQ(k.cx, 63.5);
  ASSERT_EQ(notes.size(), 1u);  // Once, when the size changed.
  EXPECT_EQ(
      notes[0],
      "depth frames are 128x96: intrinsics 64x48 scaled to fx 105.00 fy 105.00 cx 63.50 cy 47.50");
  EXPECT_EQ(large.stats().frames_processed, 5);
  EXPECT_EQ(large.stats().frames_rejected, 0);
  // Smaller than the likelihood image: wrong_size even with the aspect ratio.
  feed(large, flat_frame(2000000, 16, 12, 1500), 0);
  EXPECT_EQ(large.stats().last_error,
            "KINECT_FRAME: depth frame is 16x12, smaller than the likelihood image 20x15");
}

}  // namespace
