// Several cameras (camera_rig.hpp, docs/filter.md "Several cameras"): the `cameras:` list parses
// with one-line errors naming the key, frames are attributed to their camera by channel (its
// intrinsics, size rule, time offset and T_body_cam), the replay scheduler lets each camera's
// frame wait for its own successor only, and VO stamped at camera 0's frames moves the particles
// for every camera's frame.
#include <gtest/gtest.h>

#include <boost/program_options.hpp>
#include <cmath>
#include <fstream>
#include <memory>

#include "localizer_test_support.hpp"
#include "raymcl/init_t.hpp"
#include "raymcl/service/bus_decoder.hpp"
#include "raymcl/service/frame_scheduler.hpp"
#include "raymcl/service/localizer.hpp"
#include "raymcl/service/localizer_cli.hpp"

using namespace raymcl;
using namespace raymcl::service;
using raymcl::test::room_config;
using raymcl::test::vo_update;
namespace po = boost::program_options;

namespace {

std::string error_of(const std::string& yaml) {
  LocalizerConfig c;
  try {
    apply_localizer_yaml(yaml, "rig.yaml", "/base", c);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

/// The default mount turned to look backwards (body −X), 0.2 m behind the body origin.
Pose3d back_mount() {
  Pose3d T = default_T_body_cam();
  T.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix() * T.linear();
  T.translation() = Eigen::Vector3d(-0.2, 0.0, 0.0);
  return T;
}

/// A narrower camera of another aspect ratio than room_config's 64×48, so that a frame routed
/// to the wrong camera would be wrong_size.
const Intrinsics kBackIntrinsics{96, 48, 52.5, 52.5, 47.5, 23.5};

/// maps/room with FRONT (room_config's camera) and BACK (kBackIntrinsics, back_mount).
LocalizerConfig rig_config(bool swap_mounts = false) {
  LocalizerConfig c = room_config();
  CameraConfig front{"FRONT", c.intrinsics, c.decimation, c.T_body_cam, 0.0};
  CameraConfig back{"BACK", kBackIntrinsics, c.decimation, back_mount(), 0.0};
  if (swap_mounts) std::swap(front.T_body_cam, back.T_body_cam);
  c.cameras = {front, back};
  return c;
}

/// The true body pose of room_config's start (camera 0 at room_camera()).
Pose3d true_body(double dx = 0.0) { return test::room_camera(dx) * default_T_body_cam().inverse(); }

DepthImage render(const Map& map, const Intrinsics& k, const Pose3d& T_map_cam, std::int64_t t,
                  int camera) {
  DepthImage image = test::rendered_frame(map, k, T_map_cam, t);
  image.camera = camera;
  return image;
}

double error_m(const LocalizerOutput& out, const Pose3d& T_map_body) {
  return (out.T_map_body.translation() - T_map_body.translation()).norm();
}

}  // namespace

// ---- Config.

TEST(CameraRig, WithoutAListCameraZeroIsTheSingleCameraKeys) {
  LocalizerConfig c;
  c.intrinsics = Intrinsics{320, 240, 262.5, 262.5, 159.5, 119.5};
  c.decimation.width = 16;
  const auto cameras = rig_cameras(c);
  ASSERT_EQ(cameras.size(), 1u);
  EXPECT_EQ(cameras[0].channel, "KINECT_FRAME");
  EXPECT_EQ(cameras[0].intrinsics.width, 320);
  EXPECT_EQ(cameras[0].decimation.width, 16);
  EXPECT_TRUE(cameras[0].T_body_cam.isApprox(default_T_body_cam()));
  EXPECT_EQ(frame_channels(c), (std::vector<std::string>{"KINECT_FRAME", "OPENNI_FRAME"}));
  EXPECT_EQ(frame_camera(c, "OPENNI_FRAME"), 0);
  EXPECT_EQ(frame_camera(c, "KINECT_REL_ODOMETRY"), std::nullopt);
}

TEST(CameraRig, CamerasListParsesWithDefaultsFromTheTopLevel) {
  LocalizerConfig c;
  apply_localizer_yaml(R"(
camera:
  intrinsics: [320, 240, 262.5, 262.5, 159.5, 119.5]
likelihood: {width: 16, height: 12, window: 3}
cameras:
  - channel: KINECT_FRAME
  - channel: KINECT_FRAME_BACK
    intrinsics: [640, 480, 525, 525, 319.5, 239.5]
    T_body_cam: {xyz: [-0.2, 0, 0.5], rpy_deg: [-90, 0, 90]}
    time_offset_s: -0.004
    decimation: {width: 24, height: 18}
)",
                       "rig.yaml", "/base", c);
  ASSERT_EQ(c.cameras.size(), 2u);
  const CameraConfig& front = c.cameras[0];
  const CameraConfig& back = c.cameras[1];
  EXPECT_EQ(front.channel, "KINECT_FRAME");
  EXPECT_EQ(front.intrinsics.width, 320);
  EXPECT_EQ(front.decimation.width, 16);
  EXPECT_EQ(front.decimation.window, 3);
  EXPECT_TRUE(front.T_body_cam.isApprox(default_T_body_cam()));
  EXPECT_EQ(front.time_offset_s, 0.0);
  EXPECT_EQ(back.channel, "KINECT_FRAME_BACK");
  EXPECT_EQ(back.intrinsics.width, 640);
  EXPECT_EQ(back.decimation.width, 24);
  EXPECT_EQ(back.decimation.height, 18);
  EXPECT_EQ(back.decimation.window, 3);  // not given: the top level's
  EXPECT_DOUBLE_EQ(back.time_offset_s, -0.004);
  EXPECT_NEAR(back.T_body_cam.translation().x(), -0.2, 1e-12);
  // The back camera's optical axis (z) is body −X.
  EXPECT_TRUE((back.T_body_cam.linear() * Eigen::Vector3d::UnitZ())
                  .isApprox(-Eigen::Vector3d::UnitX(), 1e-9));
  // Camera 0 stands for the single-camera keys elsewhere.
  EXPECT_EQ(c.intrinsics.width, 320);
  EXPECT_EQ(frame_channels(c), (std::vector<std::string>{"KINECT_FRAME", "KINECT_FRAME_BACK"}));
  EXPECT_EQ(frame_camera(c, "KINECT_FRAME_BACK"), 1);
  EXPECT_EQ(frame_camera(c, "OPENNI_FRAME"), std::nullopt);
  EXPECT_EQ(input_kind(c, "OPENNI_FRAME"), InputKind::kOther);
  EXPECT_EQ(input_kind(c, "KINECT_FRAME_BACK"), InputKind::kFrame);
  EXPECT_EQ(input_kind(c, "KINECT_REL_ODOMETRY"), InputKind::kOdometry);
}

TEST(CameraRig, BadCamerasAreOneLineErrorsNamingTheKey) {
  EXPECT_EQ(error_of("cameras: {channel: A}"), "rig.yaml: cameras: expected a list");
  EXPECT_EQ(error_of("cameras: []"), "rig.yaml: cameras: empty list (leave it out for one camera)");
  EXPECT_EQ(error_of("cameras: [{intrinsics: [64, 48, 50, 50, 31.5, 23.5]}]"),
            "rig.yaml: cameras[0].channel: required (the camera's LCM channel)");
  EXPECT_EQ(error_of("cameras: [{channel: A}, {channel: A}]"),
            "rig.yaml: cameras[1].channel: 'A' is another camera's channel");
  EXPECT_EQ(error_of("cameras: [{channel: A, chanel: B}]"),
            "rig.yaml: cameras[0].chanel: unknown key");
  EXPECT_EQ(error_of("cameras: [{channel: A}, {channel: B, intrinsics: [64, 48, 0, 50, 1, 1]}]"),
            "rig.yaml: cameras[1].intrinsics: fx, fy must be positive");
  EXPECT_EQ(error_of("cameras: [{channel: A, time_offset_s: 11}]"),
            "rig.yaml: cameras[0].time_offset_s: must be in [-10, 10] s");
  EXPECT_EQ(error_of("cameras: [{channel: A, time_offset_s: soon}]"),
            "rig.yaml: cameras[0].time_offset_s: bad value 'soon'");
  EXPECT_EQ(error_of("cameras: [{channel: A, decimation: {window: 4}}]"),
            "rig.yaml: cameras[0].decimation.window: must be odd");
  EXPECT_EQ(error_of("cameras: [{channel: A, decimation: {width: 700}}]"),
            "rig.yaml: cameras[0].decimation: larger than the camera's intrinsics");
  EXPECT_EQ(error_of("cameras: [{channel: A, T_body_cam: {xyz: [1, 2]}}]"),
            "rig.yaml: cameras[0].T_body_cam.xyz: expected 3 numbers");
  EXPECT_EQ(error_of("cameras: [A]"), "rig.yaml: cameras[0]: expected a mapping");
  EXPECT_EQ(error_of("cameras: [{channel: A}]\nlcm: {channels: {kinect_frame: K}}"),
            "rig.yaml: lcm.channels.kinect_frame: not used with a cameras: list (give each "
            "camera's channel there)");
  EXPECT_EQ(
      error_of("cameras: [{channel: KINECT_REL_ODOMETRY}]"),
      "rig.yaml: cameras: channel 'KINECT_REL_ODOMETRY' is also an odometry or the init channel");
}

// ---- Decoding and routing.

TEST(CameraRig, DecoderStampsEachChannelsFramesWithItsCameraAndOffset) {
  LocalizerConfig c = rig_config();
  c.cameras[1].time_offset_s = 0.0025;
  const BusDecoder decoder(c);
  EXPECT_TRUE(decoder.subscribed("FRONT"));
  EXPECT_TRUE(decoder.subscribed("BACK"));
  EXPECT_TRUE(decoder.subscribed("KINECT_REL_ODOMETRY"));
  EXPECT_FALSE(decoder.subscribed("KINECT_FRAME"));  // the list replaces the default channels

  const auto back_bytes = test::frame_bytes(test::flat_frame(1'000'000, 96, 48, 1500));
  const BusInput back = decoder.decode("BACK", back_bytes.data(), back_bytes.size());
  ASSERT_TRUE(std::holds_alternative<DepthImage>(back));
  EXPECT_EQ(std::get<DepthImage>(back).camera, 1);
  EXPECT_EQ(std::get<DepthImage>(back).utime, 1'002'500);

  // BACK's 96×48 on FRONT (64×48 intrinsics) is another aspect ratio: refused, never used.
  const BusInput wrong = decoder.decode("FRONT", back_bytes.data(), back_bytes.size());
  ASSERT_TRUE(std::holds_alternative<Rejection>(wrong));
  EXPECT_EQ(std::get<Rejection>(wrong).reason, Reason::kWrongSize);
  EXPECT_NE(std::get<Rejection>(wrong).message.find("FRONT:"), std::string::npos);

  const auto front_bytes = test::frame_bytes(test::flat_frame(1'000'000, 64, 48, 1500));
  const BusInput front = decoder.decode("FRONT", front_bytes.data(), front_bytes.size());
  ASSERT_TRUE(std::holds_alternative<DepthImage>(front));
  EXPECT_EQ(std::get<DepthImage>(front).camera, 0);
  EXPECT_EQ(std::get<DepthImage>(front).utime, 1'000'000);
}

TEST(CameraRig, FramesUpdateWithTheCameraOfTheirChannel) {
  // Only the back camera's frames, delivered on BACK: with its own mount the body is found; with
  // the mounts swapped (frames processed as if by the forward camera) it is not. Three seeds.
  for (const std::uint64_t seed : {11u, 12u, 13u}) {
    for (const bool swapped : {false, true}) {
      LocalizerConfig config = rig_config(swapped);
      config.filter.seed = seed;
      Localizer loc(config);
      const Pose3d T_map_body = true_body();
      // Around the true body (not camera 0's frame, which the swap would move).
      raymcl::init_t init{};
      init.mode = raymcl::init_t::POSE;
      init.pose_frame = raymcl::init_t::FRAME_BODY;
      const Eigen::Quaterniond q(T_map_body.rotation());
      for (int k = 0; k < 3; ++k) init.pos[k] = T_map_body.translation()[k];
      init.orientation[0] = q.w(), init.orientation[1] = q.x(), init.orientation[2] = q.y(),
      init.orientation[3] = q.z();
      ASSERT_TRUE(loc.accept_init(init));
      LocalizerOutput last;
      for (int i = 0; i < 8; ++i) {
        const std::int64_t t = 1'000'000 + i * 100'000;
        // The body stands still, as VO says (without it the constant-velocity model drifts
        // along the back camera's wall).
        if (i > 0) loc.accept_odometry(vo_update(t - 100'000, t), t);
        // Rendered by the real back camera whatever the config says.
        DepthImage image = render(loc.map(), kBackIntrinsics, T_map_body * back_mount(), t, 0);
        auto frame = loc.accept("BACK", BusInput{std::move(image)}, t);
        ASSERT_TRUE(frame) << i;
        EXPECT_EQ(frame->camera, 1);  // by its channel, not by what the image said
        auto out = loc.process_frame(*frame);
        ASSERT_TRUE(out) << i;
        EXPECT_EQ(out->estimate.camera, 1);
        last = *out;
      }
      EXPECT_EQ(loc.stats().frames_processed, 8);
      EXPECT_EQ(loc.stats().frames_rejected, 0);
      if (!swapped) {
        EXPECT_LT(error_m(last, T_map_body), 0.15) << seed;
        EXPECT_GT(last.estimate.recovery.fit, 0.95) << seed;
      } else {
        EXPECT_GT(error_m(last, T_map_body), 0.4) << seed;
        EXPECT_LT(last.estimate.recovery.fit, 0.6) << seed;
      }
    }
  }
}

TEST(CameraRig, BothCamerasTrackAMovingBodyWithVoFromCameraZero) {
  // The body moves 0.1 m along +x per 100 ms; VO comes at camera 0's frame times only, camera 1's
  // frames are 50 ms later: every frame is predicted with VO (interpolated for camera 1's).
  Localizer loc(rig_config());
  std::vector<LocalizerOutput> outputs;
  FrameScheduler scheduler(
      loc, [&](const LocalizerOutput& out, std::int64_t) { outputs.push_back(out); });
  const auto body_at = [](std::int64_t t) {
    return true_body(1e-6 * static_cast<double>(t - 1'000'000));
  };
  for (int i = 0; i < 10; ++i) {
    const std::int64_t t0 = 1'000'000 + i * 100'000, t1 = t0 + 50'000;
    scheduler.on_input(
        "FRONT",
        render(loc.map(), loc.config().intrinsics, body_at(t0) * default_T_body_cam(), t0, 0), t0);
    if (i > 0) scheduler.on_input("KINECT_REL_ODOMETRY", vo_update(t0 - 100'000, t0, 0.1), t0);
    scheduler.on_input("BACK",
                       render(loc.map(), kBackIntrinsics, body_at(t1) * back_mount(), t1, 1), t1);
  }
  scheduler.finish();
  ASSERT_EQ(outputs.size(), 20u);
  for (std::size_t k = 0; k < outputs.size(); ++k) {
    EXPECT_EQ(outputs[k].estimate.camera, static_cast<int>(k % 2)) << k;
    EXPECT_EQ(outputs[k].utime, 1'000'000 + static_cast<std::int64_t>(k) * 50'000) << k;
    // The last frame waits for VO that never comes (the log ends): constant velocity.
    if (k > 0 && k < outputs.size() - 1) {
      EXPECT_TRUE(outputs[k].estimate.odometry_used) << k;
    }
  }
  for (std::size_t k = 10; k < outputs.size(); ++k)
    EXPECT_LT(error_m(outputs[k], body_at(outputs[k].utime)), 0.08) << k;
  EXPECT_EQ(loc.stats().frames_processed, 20);
}

TEST(CameraRig, SynchronisedFramesOfTwoCamerasAreNoDuplicates) {
  Localizer loc(rig_config());
  const Pose3d T_map_body = true_body();
  const std::int64_t t = 1'000'000;
  auto a = loc.process_frame(
      render(loc.map(), loc.config().intrinsics, T_map_body * default_T_body_cam(), t, 0));
  auto b = loc.process_frame(render(loc.map(), kBackIntrinsics, T_map_body * back_mount(), t, 1));
  ASSERT_TRUE(a && b);
  EXPECT_EQ(b->estimate.camera, 1);
  // The same camera twice at one time is a duplicate.
  EXPECT_FALSE(
      loc.process_frame(render(loc.map(), kBackIntrinsics, T_map_body * back_mount(), t, 1)));
  EXPECT_EQ(loc.stats().reasons.count(Reason::kDuplicateFrame), 1);
  // Older than the last frame of any camera: back in time.
  EXPECT_FALSE(loc.process_frame(
      render(loc.map(), loc.config().intrinsics, T_map_body * default_T_body_cam(), t - 1, 0)));
  EXPECT_EQ(loc.stats().reasons.count(Reason::kTimeBackwards), 1);
}

TEST(CameraRig, ACameraOneFrameDoesNotPushOutCameraZerosFrameWaitingForVo) {
  Localizer loc(rig_config());
  std::vector<std::int64_t> processed;
  FrameScheduler scheduler(
      loc, [&](const LocalizerOutput& out, std::int64_t) { processed.push_back(out.utime); });
  const Pose3d T_map_body = true_body();
  const auto front = [&](std::int64_t t) {
    return render(loc.map(), loc.config().intrinsics, T_map_body * default_T_body_cam(), t, 0);
  };
  const auto back = [&](std::int64_t t) {
    return render(loc.map(), kBackIntrinsics, T_map_body * back_mount(), t, 1);
  };
  scheduler.on_input("FRONT", front(1'000'000), 1'000'000);  // first frame: at once
  ASSERT_EQ(processed.size(), 1u);
  scheduler.on_input("FRONT", front(1'100'000), 1'100'000);  // waits for VO (1.0, 1.1]
  scheduler.on_input("BACK", back(1'150'000), 1'150'000);    // waits too, later
  EXPECT_EQ(processed.size(), 1u);  // camera 1's frame forces nothing of camera 0
  scheduler.on_input("KINECT_REL_ODOMETRY", vo_update(1'000'000, 1'100'000), 1'160'000);
  ASSERT_EQ(processed.size(), 2u);  // camera 0's frame with its VO; camera 1's still waits
  EXPECT_EQ(processed[1], 1'100'000);
  scheduler.on_input("BACK", back(1'250'000), 1'250'000);  // camera 1's next: the older one goes
  ASSERT_EQ(processed.size(), 3u);
  EXPECT_EQ(processed[2], 1'150'000);
  scheduler.finish();
  EXPECT_EQ(processed.size(), 4u);
  EXPECT_EQ(loc.stats().frames_processed, 4);
  EXPECT_EQ(loc.stats().frames_dropped, 0);
}

TEST(CameraRig, IntrinsicsFlagWithACamerasListIsAUsageError) {
  const std::string path = ::testing::TempDir() + "/rig_cli.yaml";
  std::ofstream(path) << "cameras: [{channel: FRONT}, {channel: BACK}]\n";
  po::options_description options;
  add_localizer_options(options);
  const std::vector<std::string> args = {"prog", "--config", path, "--intrinsics",
                                         "64,48,52.5,52.5,31.5,23.5"};
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  po::variables_map vm;
  po::store(po::parse_command_line(static_cast<int>(argv.size()), argv.data(), options), vm);
  try {
    localizer_config_from(vm);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "--intrinsics: the config has a cameras: list; give each camera's intrinsics "
                 "there");
  }
  // Without the flag the list loads, camera 0 standing for the single-camera keys.
  po::variables_map plain;
  po::store(po::parse_command_line(3, argv.data(), options), plain);
  const LocalizerConfig c = localizer_config_from(plain);
  ASSERT_EQ(c.cameras.size(), 2u);
  EXPECT_EQ(frame_camera(c, "BACK"), 1);
}

TEST(CameraRig, GapsAreCountedPerCameraWhateverThePhaseOfTheRig) {
  // Camera 1's frames 20 ms after camera 0's, both at 10 Hz: intervals alternate 20 and 80 ms,
  // which is no gap; one missing frame of camera 1 is.
  Localizer loc(rig_config());
  for (int i = 0; i < 14; ++i) {
    const std::int64_t t0 = 1'000'000 + i * 100'000;
    ASSERT_TRUE(loc.process_frame(test::flat_frame(t0, 64, 48, 1500))) << i;
    if (i == 11) continue;  // lost
    DepthImage back = test::flat_frame(t0 + 20'000, 96, 48, 1500);
    back.camera = 1;
    ASSERT_TRUE(loc.process_frame(back)) << i;
  }
  EXPECT_EQ(loc.stats().reasons.count(Reason::kInputGap), 1);
  EXPECT_EQ(loc.stats().frames_processed, 27);
}
