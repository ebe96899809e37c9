// Fault injection on the pipeline (issue "Reliability and security"): raymcl-sim logs edited
// here (VO dropouts, invalid and hostile messages, a kidnapped camera), replayed by
// raymcl-replay; global initialisation; missing, empty and corrupt files for raymcl-replay and
// raymcl-daemon. Every test works in its own temp dir (unique_test_dir_name()).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <map>

#include "fovis/update_t.hpp"
#include "kinect/frame_msg_t.hpp"
#include "pipeline_test_support.hpp"
#include "raymcl/estimate_t.hpp"
#include "raymcl/mesh_io.hpp"
#include "raymcl/status_t.hpp"

using namespace raymcl;
using namespace raymcl::test;

namespace {

constexpr int kFrames = 80;  // 8 s at 10 Hz.

std::vector<std::uint8_t> encoded(const auto& msg) {
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(msg.getEncodedSize()));
  msg.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return bytes;
}

template <class T>
T decode(const std::vector<std::uint8_t>& bytes) {
  T msg;
  EXPECT_GE(msg.decode(bytes.data(), 0, static_cast<int>(bytes.size())), 0);
  return msg;
}

/// A fresh dir with an 80-frame office tour (sim.lcm, gt.txt).
std::string office_log(int seed = 3) {
  const std::string dir = fresh_dir(unique_test_dir_name("faults"));
  const auto r = simulate_office(dir, kFrames, seed);
  EXPECT_EQ(r.exit_code, 0) << "raymcl-sim failed: " << r.output;
  return dir;
}

std::string replay(const std::string& log, const std::string& gt, const std::string& out_prefix,
                   const std::string& extra = "") {
  return bin("raymcl-replay") + " --config " + source("maps/office/raymcl.yaml") +
         " --intrinsics " + kTestIntrinsics + " --log " + log + " --init-tum " + gt +
         " --particles 500 --quiet --tum-out " + out_prefix + ".txt --out-log " + out_prefix +
         ".lcm " + extra;
}

/// The last RAYMCL_STATUS of a replay's --out-log, and its reasons as a map.
struct Status {
  raymcl::status_t msg;
  std::map<std::string, std::int64_t> reasons;
};
Status last_status(const std::string& out_log) {
  Status s{};
  const auto status = decode_channel<raymcl::status_t>(read_log(out_log), "RAYMCL_STATUS");
  EXPECT_FALSE(status.empty()) << out_log;
  if (status.empty()) return s;
  s.msg = status.back();
  for (int i = 0; i < s.msg.n_reasons; ++i) s.reasons[s.msg.reason[i]] = s.msg.reason_count[i];
  return s;
}

std::vector<std::uint8_t> depth_frame(std::int64_t utime, int w, int h, std::uint16_t value) {
  kinect::frame_msg_t f{};
  f.timestamp = utime;
  f.image.timestamp = utime;
  f.image.image_data_format = kinect::image_msg_t::VIDEO_NONE;
  f.depth.timestamp = utime;
  f.depth.width = static_cast<std::int16_t>(w);
  f.depth.height = static_cast<std::int16_t>(h);
  f.depth.depth_data.assign(static_cast<std::size_t>(w) * h * 2, 0);
  for (std::size_t i = 0; i < f.depth.depth_data.size(); i += 2) {
    f.depth.depth_data[i] = static_cast<std::uint8_t>(value & 0xff);
    f.depth.depth_data[i + 1] = static_cast<std::uint8_t>(value >> 8);
  }
  f.depth.depth_data_nbytes = static_cast<std::int32_t>(f.depth.depth_data.size());
  f.depth.depth_data_format = kinect::depth_msg_t::DEPTH_MM;
  f.depth.compression = kinect::depth_msg_t::COMPRESSION_NONE;
  f.depth.uncompressed_size = f.depth.depth_data_nbytes;
  return encoded(f);
}

std::vector<std::uint8_t> vo(std::int64_t prev, std::int64_t curr, double tx) {
  fovis::update_t u{};
  u.prev_timestamp = prev;
  u.timestamp = curr;
  u.translation[0] = tx;
  u.rotation[0] = 1.0;
  u.estimate_status = fovis::update_t::ESTIMATE_VALID;
  return encoded(u);
}

/// Position errors of a replay's estimates (TUM out) against ground truth, in time order.
std::vector<std::pair<std::int64_t, double>> errors_over_time(const std::string& tum,
                                                              const std::string& gt) {
  const auto truth = service::read_tum(gt);
  std::vector<std::pair<std::int64_t, double>> out;
  for (const auto& e : service::read_tum(tum)) {
    Pose3d T;
    if (service::interpolate_pose(truth, e.utime, 60000, T))
      out.push_back({e.utime, (e.T_map_cam.translation() - T.translation()).norm()});
  }
  return out;
}

/// Time (s after `from`) after which every error stays below `threshold`; inf if never.
double converged_after(const std::vector<std::pair<std::int64_t, double>>& errors,
                       std::int64_t from, double threshold) {
  std::int64_t last_bad = from;
  bool any = false;
  for (const auto& [t, err] : errors) {
    if (t < from) continue;
    any = true;
    if (err >= threshold) last_bad = t;
  }
  if (!any || (!errors.empty() && errors.back().second >= threshold)) return INFINITY;
  return (last_bad - from) * 1e-6;
}

}  // namespace

// Visual odometry drops out for 2 s (no KINECT_REL_ODOMETRY at all): the filter predicts with
// its constant-velocity model and keeps tracking.
TEST(Faults, VoDropoutOfTwoSecondsKeepsTracking) {
  const std::string dir = office_log();
  const auto events = read_log(dir + "/sim.lcm");
  ASSERT_FALSE(events.empty());
  const std::int64_t t0 = events.front().timestamp;
  std::vector<LoggedEvent> edited;
  int removed = 0;
  for (const auto& e : events) {
    if (e.channel == "KINECT_REL_ODOMETRY" && e.timestamp > t0 + 3000000 &&
        e.timestamp <= t0 + 5000000) {
      ++removed;
      continue;
    }
    edited.push_back(e);
  }
  EXPECT_EQ(removed, 20);
  write_log(dir + "/dropout.lcm", edited);
  const auto r = run(replay(dir + "/dropout.lcm", dir + "/gt.txt", dir + "/est"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto errors = errors_over_time(dir + "/est.txt", dir + "/gt.txt");
  ASSERT_EQ(errors.size(), static_cast<std::size_t>(kFrames));
  std::vector<double> e;
  double during = 0.0;
  for (const auto& [t, err] : errors) {
    e.push_back(err);
    if (t > t0 + 3000000 && t <= t0 + 5000000) during = std::max(during, err);
  }
  EXPECT_LT(median_of(e), 0.2);
  EXPECT_LT(errors.back().second, 0.3);
  EXPECT_LT(during, 0.5) << "max error during the dropout";
  std::printf("VO dropout: median error %.3f m, max during the dropout %.3f m, final %.3f m\n",
              median_of(e), during, errors.back().second);
  if (std::getenv("RAYMCL_TEST_VERBOSE"))
    for (const auto& [t, err] : errors) std::printf("  %.1f s  %.3f m\n", (t - t0) * 1e-6, err);
  const Status s = last_status(dir + "/est.lcm");
  EXPECT_EQ(s.msg.frames_processed, kFrames);
  EXPECT_EQ(s.msg.odometry_received, kFrames - 1 - removed);
}

// Invalid and hostile inputs in the middle of a good log: all-zero depth frames, frames of the
// wrong size, NaN and infinite VO, VO and frames going back in time, duplicated and reordered
// messages. Each is counted under its reason on RAYMCL_STATUS, skipped, and tracking goes on.
TEST(Faults, BadInputsAreCountedReportedAndSkipped) {
  const std::string dir = office_log();
  const auto events = read_log(dir + "/sim.lcm");
  std::vector<LoggedEvent> frames, vos, others;
  for (const auto& e : events) {
    if (e.channel == "KINECT_FRAME")
      frames.push_back(e);
    else if (e.channel == "KINECT_REL_ODOMETRY")
      vos.push_back(e);
  }
  ASSERT_EQ(frames.size(), static_cast<std::size_t>(kFrames));
  ASSERT_EQ(vos.size(), static_cast<std::size_t>(kFrames - 1));
  // vos[k - 1] ends at frame k (0-based frames).
  std::vector<LoggedEvent> out;
  int injected = 0, swapped = 0;
  bool vo_sent_early = false;
  for (int k = 0; k < kFrames; ++k) {
    const LoggedEvent& f = frames[k];
    const std::int64_t t = f.timestamp;
    const int kind = k % 10;
    const bool has_vo = k > 0;
    if (kind == 8 && has_vo) {  // Duplicated VO, both before their frame.
      out.push_back(vos[k - 1]);
      out.push_back(vos[k - 1]);
      out.push_back(f);
      continue;
    }
    out.push_back(f);
    if (kind == 9 &&
        k + 1 < kFrames) {  // VO of the next frame first: this frame's is out of order.
      out.push_back(vos[k]);
      out.push_back(vos[k - 1]);
      vo_sent_early = true;
      ++swapped;
      continue;
    }
    if (has_vo && !vo_sent_early) out.push_back(vos[k - 1]);
    vo_sent_early = false;
    if (kind == 2) {
      ++injected;
      out.push_back({t + 1, "KINECT_FRAME", depth_frame(t + 1, 320, 240, 0)});     // all invalid
      out.push_back({t + 1, "KINECT_FRAME", depth_frame(t + 1, 100, 100, 1500)});  // wrong size
      out.push_back({t + 2, "KINECT_REL_ODOMETRY", vo(t + 9, t + 8, 0.0)});        // backwards
    } else if (kind == 4) {
      out.push_back({t + 1, "KINECT_REL_ODOMETRY", vo(t + 4, t + 5, NAN)});
      out.push_back({t + 1, "KINECT_REL_ODOMETRY", vo(t + 6, t + 7, INFINITY)});
    } else if (kind == 6) {
      out.push_back({t + 1, "KINECT_FRAME", frames[k - 1].data});  // an old frame: time goes back
      out.push_back({t + 1, "KINECT_FRAME", f.data});              // the same frame again
    }
  }
  ASSERT_EQ(injected, 8);
  ASSERT_EQ(swapped, 7);
  write_log(dir + "/bad.lcm", out);
  const auto r = run(replay(dir + "/bad.lcm", dir + "/gt.txt", dir + "/est"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Status s = last_status(dir + "/est.lcm");
  EXPECT_EQ(s.msg.frames_processed, kFrames);
  EXPECT_EQ(s.msg.frames_received, kFrames + 4 * 8);
  EXPECT_EQ(s.msg.frames_rejected, 4 * 8);
  EXPECT_EQ(s.msg.frames_received,
            s.msg.frames_processed + s.msg.frames_dropped + s.msg.frames_rejected);
  EXPECT_EQ(s.msg.messages_undecodable, 0);
  EXPECT_EQ(s.reasons.at("no_valid_depth"), 8);
  EXPECT_EQ(s.reasons.at("wrong_size"), 8);
  EXPECT_EQ(s.reasons.at("non_finite"), 16);
  EXPECT_EQ(s.reasons.at("backwards"), 8);
  EXPECT_EQ(s.reasons.at("time_backwards"), 8);
  EXPECT_EQ(s.reasons.at("duplicate_frame"), 8);
  EXPECT_EQ(s.reasons.at("duplicate"), 8);
  // A swapped pair: the next frame's VO reaches past this frame, so this frame goes at once
  // (its VO can no longer be composed: it starts before the newest update ends), and its own VO,
  // coming after that, is stale. No VO in order is ever stale.
  EXPECT_EQ(s.reasons.at("stale"), swapped);
  EXPECT_EQ(s.reasons.count("out_of_order"), 0u);
  EXPECT_EQ(s.msg.odometry_received,
            (kFrames - 1) + 8 + 8 + 16);  // + duplicates, backwards, NaN/inf
  EXPECT_EQ(s.msg.odometry_rejected, 8 + 8 + 16 + swapped);
  const auto errors = errors_over_time(dir + "/est.txt", dir + "/gt.txt");
  ASSERT_EQ(errors.size(), static_cast<std::size_t>(kFrames));
  std::vector<double> e;
  for (const auto& [t, err] : errors) e.push_back(err);
  EXPECT_LT(median_of(e), 0.15);
  EXPECT_LT(errors.back().second, 0.3);
}

// The camera jumps 14 m, from the bundled furnished room into another one next door, and
// the VO shows no motion across the jump (two simulated walks glued together). Augmented-MCL
// recovery must report UNCERTAIN or LOST and find the camera again within 5 s.
// (The bundled office is no place for this test: most of that extruded floor plan is a row of
// look-alike rooms, and a camera carried into one of them locks onto a twin that fits exactly as
// well; global initialisation there needs the first-frame search, GlobalInitialisationInTheOffice.)
TEST(Faults, KidnappedCameraIsFoundAgainWithin5s) {
  const std::string dir = fresh_dir(unique_test_dir_name("faults"));
  // The map: maps/room (6.5 × 5.5 m) and, 12 m further along x, a stretched copy of it
  // (x × 1.3, y × 0.85): furniture of other sizes in a room of another shape, so that no view of
  // one room is a view of the other (a mirrored copy is not enough: many views of a room look
  // like their mirror images at 20 × 15 pixels).
  const TriangleMesh room = load_mesh(source("maps/room/room.ply"));
  TriangleMesh other = room;
  for (auto& v : other.vertices) v = Eigen::Vector3f(12.0f + 1.3f * v.x(), 0.85f * v.y(), v.z());
  TriangleMesh map = room;
  map.append(other);
  const std::string map_file = dir + "/two_rooms.ply";
  write_ply(map, map_file);
  // Walks: counter-clockwise circles at 0.5 m/s, 1.4 m up, looking ahead and 8° down, around
  // the middle of each room.
  const auto circle = [](Eigen::Vector2d centre, double radius, double phase, double t) {
    const double a = phase + 0.5 * t / radius;
    const Eigen::Vector3d p(centre.x() + radius * std::cos(a), centre.y() + radius * std::sin(a),
                            1.4);
    const Eigen::Matrix3d R = rpy_to_rotation(0.0, 0.14, a + M_PI / 2) * R_body_optical();
    return make_pose(p, Eigen::Quaterniond(R));
  };
  std::vector<service::StampedPose> walk;
  const std::int64_t t0 = 1000000000;
  for (int i = 0; i < 50; ++i)  // Room A, ending on its far side from room B.
    walk.push_back({t0 + i * 100000, circle({3.0, 2.5}, 1.6, M_PI / 2, 0.1 * (i - 49))});
  for (int i = 0; i < 70; ++i)
    walk.push_back({t0 + (50 + i) * 100000, circle({15.9, 2.1}, 1.4, 0.0, 0.1 * i)});
  service::write_tum(dir + "/walk.txt", walk);
  auto r = run(bin("raymcl-sim") + " --map " + map_file + " --trajectory " + dir +
               "/walk.txt --seed 4 --intrinsics " + kTestIntrinsics +
               " --no-rgb --quiet --out-log " + dir + "/raw.lcm --gt-tum " + dir + "/gt.txt");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::int64_t t_jump = walk[50].utime;
  // The VO across the jump saw no motion.
  auto events = read_log(dir + "/raw.lcm");
  int edited = 0;
  for (auto& e : events) {
    if (e.channel != "KINECT_REL_ODOMETRY") continue;
    auto u = decode<fovis::update_t>(e.data);
    if (u.timestamp != t_jump) continue;
    for (double& x : u.translation) x = 0.0;
    u.rotation[0] = 1.0;
    u.rotation[1] = u.rotation[2] = u.rotation[3] = 0.0;
    e.data = encoded(u);
    ++edited;
  }
  ASSERT_EQ(edited, 1);
  write_log(dir + "/kidnap.lcm", events);

  r = run(bin("raymcl-replay") + " --config " + source("maps/room/raymcl.yaml") + " --map " +
          map_file + " --intrinsics " + kTestIntrinsics + " --log " + dir +
          "/kidnap.lcm --init-tum " + dir + "/gt.txt --particles 500 --quiet --tum-out " + dir +
          "/est.txt --out-log " + dir + "/est.lcm");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto errors = errors_over_time(dir + "/est.txt", dir + "/gt.txt");
  ASSERT_EQ(errors.size(), walk.size());
  // Tracking before the jump.
  std::vector<double> before;
  for (const auto& [t, err] : errors)
    if (t < t_jump) before.push_back(err);
  EXPECT_LT(median_of(before), 0.15);
  EXPECT_GT(errors[50].second, 10.0) << "the jump is not a kidnapping";
  const double found_after = converged_after(errors, t_jump, 0.3);
  EXPECT_LT(found_after, 5.0) << "kidnapped camera not found again within 5 s";
  // Between the jump and recovery the filter says it is not sure; once found, it tracks.
  const auto estimates =
      decode_channel<raymcl::estimate_t>(read_log(dir + "/est.lcm"), "RAYMCL_ESTIMATE");
  ASSERT_EQ(estimates.size(), walk.size());
  int unsure = 0, confident_and_wrong = 0;
  for (std::size_t i = 50; i < estimates.size(); ++i) {
    const bool unsure_now = estimates[i].status == raymcl::estimate_t::LOST ||
                            estimates[i].status == raymcl::estimate_t::UNCERTAIN;
    if (errors[i].second < 0.3) continue;
    unsure += unsure_now;
    // The frames right after the jump may still say TRACKING: w_fast needs a few to react.
    if (!unsure_now && errors[i].second > 1.0 && estimates[i].utime > t_jump + 500000)
      ++confident_and_wrong;
  }
  EXPECT_GE(unsure, 1);
  EXPECT_EQ(confident_and_wrong, 0)
      << "TRACKING more than 1 m away from the camera 0.5 s after the jump";
  std::printf(
      "kidnap: jump %.1f m, found again after %.1f s, %d unsure estimates, final error %.3f m\n",
      errors[50].second, found_after, unsure, errors.back().second);
  if (std::getenv("RAYMCL_TEST_VERBOSE"))
    for (std::size_t i = 45; i < estimates.size(); ++i)
      std::printf("  %zu status %d particles %d ll %.3f error %.2f\n", i, estimates[i].status,
                  estimates[i].particle_count, estimates[i].mean_pixel_log_likelihood,
                  errors[i].second);
}

// Global initialisation (--init-global) over the room's free space converges within 10 s.
TEST(Faults, GlobalInitialisationConvergesInTheRoomWithin10s) {
  const std::string dir = fresh_dir(unique_test_dir_name("faults"));
  auto r = run(bin("raymcl-sim") + " --map " + source("maps/room/room.ply") +
               " --path random --frames 100 --rate 10 --seed 5 --intrinsics " + kTestIntrinsics +
               " --no-rgb --quiet --out-log " + dir + "/sim.lcm --gt-tum " + dir + "/gt.txt");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run(bin("raymcl-replay") + " --config " + source("maps/room/raymcl.yaml") + " --intrinsics " +
          kTestIntrinsics + " --log " + dir + "/sim.lcm --init-global --quiet --tum-out " + dir +
          "/est.txt");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto errors = errors_over_time(dir + "/est.txt", dir + "/gt.txt");
  ASSERT_EQ(errors.size(), 100u);
  const double converged = converged_after(errors, errors.front().first, 0.3);
  EXPECT_LT(converged, 10.0);
  std::printf("global init (room): converged after %.1f s of log\n", converged);
}

// The bundled office (40 × 30 m, rows of look-alike rooms along straight corridors): from a cold
// start, global initialisation finds the camera within 10 s on half the short tours thanks to the
// annealed search of its first frame (GlobalSearchParams); without it, on hardly any. The other
// tours start in a room or corridor that has a twin elsewhere which fits every frame of the tour
// as well (measured: explained fraction 1.0 at 20-26 m from the camera), which no localizer can
// tell apart. Tours: raymcl-sim --path random, seeds 7–12. The margins allow a tour or two either
// way: the counts move with the random streams (on the development machine 3 of 6 with the
// search, 1 without; the previous filter's 5 of 6 was one stream's result, 3 of 6 on AVX2).
TEST(Faults, GlobalInitialisationInTheOfficeWithAndWithoutTheSearch) {
  const std::string dir = fresh_dir(unique_test_dir_name("faults"));
  const std::string office = source("maps/office/office.ply");
  {
    // The bundled config with the search off.
    std::ifstream in(source("maps/office/raymcl.yaml"));
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto at = text.find("  rounds: 6");
    ASSERT_NE(at, std::string::npos);
    text.replace(at, 11, "  rounds: 0");
    std::ofstream(dir + "/no_search.yaml") << text;
  }
  int within_10s[2] = {0, 0};
  for (int seed = 7; seed <= 12; ++seed) {
    const std::string tour = dir + "/tour" + std::to_string(seed);
    auto r = run(bin("raymcl-sim") + " --map " + office +
                 " --path random --frames 100 --rate 10 --seed " + std::to_string(seed) +
                 " --intrinsics " + kTestIntrinsics + " --no-rgb --quiet --out-log " + tour +
                 ".lcm --gt-tum " + tour + "_gt.txt");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    for (int search = 0; search < 2; ++search) {
      const std::string config =
          search ? source("maps/office/raymcl.yaml") : dir + "/no_search.yaml";
      const std::string est = tour + "_est" + std::to_string(search) + ".txt";
      r = run(bin("raymcl-replay") + " --config " + config + " --map " + office + " --intrinsics " +
              kTestIntrinsics + " --log " + tour + ".lcm --init-global --quiet --tum-out " + est);
      ASSERT_EQ(r.exit_code, 0) << r.output;
      const auto errors = errors_over_time(est, tour + "_gt.txt");
      ASSERT_EQ(errors.size(), 100u);
      const double converged = converged_after(errors, errors.front().first, 0.3);
      within_10s[search] += converged < 10.0;
      std::printf("global init (office), tour %d, %s search: converged after %.1f s\n", seed,
                  search ? "with" : "without", converged);
    }
  }
  EXPECT_GE(within_10s[1], 2) << "of 6 tours, with the search";
  EXPECT_GE(within_10s[1], within_10s[0] + 1);
}

// A missing, empty or corrupt map, config or log: one clear error naming the file, exit 1.
TEST(Faults, MissingEmptyOrCorruptFilesGiveOneErrorNamingTheFile) {
  const std::string dir = fresh_dir(unique_test_dir_name("faults"));
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir + "/" + name, std::ios::binary) << text;
    return dir + "/" + name;
  };
  const std::string empty_map = write("empty.ply", "");
  const std::string corrupt_map =
      write("corrupt.ply", "ply\nformat ascii 1.0\nelement vertex 3\n\x01\x02garbage");
  const std::string empty_config = write("empty.yaml", "");
  const std::string corrupt_config = write("corrupt.yaml", "filter: [1, 2\n  particles: {{{\n");
  const std::string empty_log = write("empty.lcm", "");
  const std::string corrupt_log = write("corrupt.lcm", std::string(4096, '\x5a'));
  const std::string room = source("maps/room/room.ply");
  // A small valid log for the map/config cases.
  auto r = run(bin("raymcl-sim") + " --map " + room +
               " --path random --frames 3 --rate 10 --intrinsics " + kTestIntrinsics +
               " --no-rgb --quiet --out-log " + dir + "/ok.lcm");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string ok_log = dir + "/ok.lcm";
  const std::string init = " --intrinsics " + std::string(kTestIntrinsics) +
                           " --init-pose 3,2.5,1.4,0.5,-0.5,0.5,-0.5 --quiet";

  struct Case {
    std::string what, args, file;
  };
  const std::vector<Case> cases = {
      {"missing map", " --map " + dir + "/nope.ply", dir + "/nope.ply"},
      {"empty map", " --map " + empty_map, empty_map},
      {"corrupt map", " --map " + corrupt_map, corrupt_map},
      {"missing config", " --map " + room + " --config " + dir + "/nope.yaml", dir + "/nope.yaml"},
      {"empty config", " --map " + room + " --config " + empty_config, empty_config},
      {"corrupt config", " --map " + room + " --config " + corrupt_config, corrupt_config},
  };
  for (const auto& c : cases) {
    for (const std::string program : {"raymcl-replay", "raymcl-daemon"}) {
      const std::string input = program == std::string("raymcl-replay")
                                    ? " --log " + ok_log
                                    : " --lcm-url 'file://" + ok_log + "' --lcm-out-url 'file://" +
                                          dir + "/out.lcm?mode=w'";
      r = run(bin(program) + c.args + init + input);
      EXPECT_EQ(r.exit_code, 1) << program << ", " << c.what << ": " << r.output;
      EXPECT_NE(r.output.find(c.file), std::string::npos)
          << program << ", " << c.what << ": " << r.output;
      EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1)
          << program << ", " << c.what << ": not one line: " << r.output;
      EXPECT_EQ(r.output.rfind(program + ": ", 0), 0u) << r.output;
    }
  }
  const std::vector<Case> logs = {
      {"missing log", dir + "/nope.lcm", dir + "/nope.lcm"},
      {"empty log", empty_log, empty_log},
      {"corrupt log", corrupt_log, corrupt_log},
  };
  for (const auto& c : logs) {
    r = run(bin("raymcl-replay") + " --map " + room + init + " --log " + c.args);
    EXPECT_EQ(r.exit_code, 1) << "raymcl-replay, " << c.what << ": " << r.output;
    EXPECT_NE(r.output.find(c.file), std::string::npos) << c.what << ": " << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << c.what << ": " << r.output;
    r = run(bin("raymcl-daemon") + " --map " + room + init + " --lcm-url 'file://" + c.args +
            "' --lcm-out-url 'file://" + dir + "/out.lcm?mode=w'");
    EXPECT_EQ(r.exit_code, 1) << "raymcl-daemon, " << c.what << ": " << r.output;
    EXPECT_NE(r.output.find(c.file), std::string::npos) << c.what << ": " << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << c.what << ": " << r.output;
  }
}
