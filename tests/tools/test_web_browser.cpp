// raymcl-web in a real browser (issue 18): headless Chromium loads the page while a recorded
// run plays on a private LCM bus (lcm-logplayer, UDP multicast in a network namespace); the
// screenshot shows the map, the cloud and the estimate where they belong; the page gets the
// estimates at the bus's rate; a pose dragged with the mouse reaches a running raymcl-daemon as
// RAYMCL_INIT, and it localizes from there; a recorded run plays and jumps with its slider.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <fstream>
#include <lcm/lcm-cpp.hpp>
#include <mutex>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <thread>

#include "devtools.hpp"
#include "program_runner.hpp"
#include "raymcl/estimate_t.hpp"
#include "raymcl/init_t.hpp"
#include "raymcl/pose.hpp"
#include "raymcl/service/localizer_config.hpp"
#include "raymcl/service/tum_trajectory.hpp"
#include "raymcl/status_t.hpp"
#include "test_support.hpp"
#include "web_test_support.hpp"

using namespace raymcl;
using namespace raymcl::test;

namespace {

constexpr int kWebPort = 8080;
constexpr int kDebugPort = 9222;

double number(const tools::JsonValue& v, const std::string& path) { return json_at(v, path); }

/// Pixels of `image` (BGR) within `radius` of (cx, cy) whose colour is within `tolerance` of
/// rgb in every channel.
int count_near(const cv::Mat& image, double cx, double cy, double radius, cv::Vec3i rgb,
               int tolerance) {
  int n = 0;
  for (int y = std::max(0, static_cast<int>(cy - radius));
       y <= std::min(image.rows - 1, static_cast<int>(cy + radius)); ++y)
    for (int x = std::max(0, static_cast<int>(cx - radius));
         x <= std::min(image.cols - 1, static_cast<int>(cx + radius)); ++x) {
      if ((x - cx) * (x - cx) + (y - cy) * (y - cy) > radius * radius) continue;
      const cv::Vec3b p = image.at<cv::Vec3b>(y, x);
      if (std::abs(p[2] - rgb[0]) <= tolerance && std::abs(p[1] - rgb[1]) <= tolerance &&
          std::abs(p[0] - rgb[2]) <= tolerance)
        ++n;
    }
  return n;
}

/// The page's colours (www/map_view.js COLORS).
const cv::Vec3i kCloud{245, 120, 20}, kEstimate{20, 90, 200}, kWall{20, 20, 20},
    kFree{255, 255, 255};

/// The true body pose at time t_s (the simulator's camera poses through the config's mount).
Pose3d true_body_pose(const std::vector<service::StampedPose>& truth, double t_s) {
  const Pose3d T_body_cam =
      service::load_localizer_config(source_path("maps/office/raymcl.yaml")).T_body_cam;
  Pose3d T_map_cam;
  if (!service::interpolate_pose(truth, static_cast<std::int64_t>(std::llround(t_s * 1e6)), 200000,
                                 T_map_cam))
    return Pose3d(Eigen::Translation3d(1e9, 1e9, 1e9));
  return T_map_cam * T_body_cam.inverse();
}

cv::Mat decode_png(const std::string& png, const std::string& save_as) {
  std::ofstream(save_as, std::ios::binary) << png;
  return cv::imdecode(
      cv::Mat(1, static_cast<int>(png.size()), CV_8UC1, const_cast<char*>(png.data())),
      cv::IMREAD_COLOR);
}

/// The centre of an element of the page, in viewport pixels.
std::pair<double, double> element_centre(Chromium& browser, const std::string& id) {
  const tools::JsonValue r = browser.evaluate("(() => { const r = document.getElementById('" + id +
                                              "').getBoundingClientRect(); return {x: r.left + "
                                              "r.width / 2, y: r.top + r.height / 2}; })()");
  return {number(r, "x"), number(r, "y")};
}

}  // namespace

TEST(WebBrowser, LivePageShowsTheMapTheCloudAndTheEstimateAtTheBusRate) {
  RAYMCL_REQUIRE_CHROMIUM(chromium);
  RAYMCL_REQUIRE_PRIVATE_NETWORK();
  const TestDir scratch("web_browser");
  const std::string dir = scratch.path();
  const SimulatedRun run = simulate_office_run(dir, 120);
  ChildProcess web(web_command(kWebPort, {"--lcm-url", kTestLcmUrl}), dir + "/web.log");
  ASSERT_TRUE(wait_for_http(kWebPort)) << web.output();
  Chromium browser(chromium, dir, kDebugPort);
  browser.navigate("http://127.0.0.1:8080/");
  ASSERT_TRUE(browser.wait_for("window.raymcl && raymcl.ready()", 30)) << browser.output();

  ChildProcess player({"lcm-logplayer", "-l", kTestLcmUrl, "-s", "1", dir + "/merged.lcm"},
                      dir + "/player.log");
  ASSERT_TRUE(browser.wait_for(
      "raymcl.state.counts.estimate >= 20 && raymcl.state.particles && raymcl.state.depth && "
      "raymcl.state.status",
      40))
      << web.output() << player.output();
  // The log holds one estimate per 10 Hz frame: the page gets them all, at that rate.
  const double n0 = browser.evaluate("raymcl.state.counts.estimate").as_number();
  const auto t0 = std::chrono::steady_clock::now();
  std::this_thread::sleep_for(std::chrono::seconds(3));
  const double n1 = browser.evaluate("raymcl.state.counts.estimate").as_number();
  const double rate =
      (n1 - n0) / std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_NEAR(rate, 10.0, 2.0) << "estimates per second in the page";

  // Freeze the picture: stop the bus, let the page draw the last state.
  player.stop(SIGINT);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  // Where things are on the page (its own transform from map metres to pixels).
  const std::string where = R"js((() => {
      const s = raymcl.state, v = raymcl.view, e = s.estimate, p = s.particles;
      let mx = 0, my = 0;
      for (let i = 0; i < p.n; ++i) { mx += p.xyyw[4 * i]; my += p.xyyw[4 * i + 1]; }
      mx /= p.n; my /= p.n;
      const [ex, ey] = v.mapToPage(e.x, e.y), [cx, cy] = v.mapToPage(mx, my);
      const b = s.hello.map;
      const [lx, ly0] = v.mapToPage(b.x_min, b.y_min + 0.3 * (b.y_max - b.y_min));
      const [, ly1] = v.mapToPage(b.x_min, b.y_min + 0.7 * (b.y_max - b.y_min));
      const d = s.depth;
      let diffs = [];
      if (d.simulated) for (let i = 0; i < d.w * d.h; ++i)
        if (d.measured[i] > 0 && d.simulated[i] > 0) diffs.push(i);
      const r = document.getElementById('map').getBoundingClientRect();
      const top = document.getElementById('toolbar').getBoundingClientRect().bottom;
      return {t: e.t, x: e.x, y: e.y, ex, ey, cx, cy, n: p.n, lx, ly0, ly1, top,
              scale: v.scale, map_right: r.right, map_bottom: r.bottom, depth_pairs: diffs.length,
              received: s.status.received, trajectory: s.trajectory.length};
    })())js";
  const tools::JsonValue at = browser.evaluate(where);
  const cv::Mat shot = decode_png(browser.screenshot_png(), dir + "/live.png");
  ASSERT_FALSE(shot.empty());

  // What the page holds agrees with the truth (the estimate is the localizer's, drawn as is).
  const Pose3d truth = true_body_pose(service::read_tum(dir + "/gt.txt"), number(at, "t"));
  EXPECT_LT(std::hypot(number(at, "x") - truth.translation().x(),
                       number(at, "y") - truth.translation().y()),
            0.3);
  EXPECT_GT(number(at, "received"), 20);
  EXPECT_GT(number(at, "trajectory"), 10);
  const auto page_point = [&](double x, double y) {
    const tools::JsonValue p =
        browser.evaluate("(() => { const [x, y] = raymcl.view.mapToPage(" + std::to_string(x) +
                         ", " + std::to_string(y) + "); return {x, y}; })()");
    return std::make_pair(number(p, "x"), number(p, "y"));
  };

  // The whole map: walls along its outer edge, free space, the estimate where the truth is.
  int wall_rows = 0, rows = 0;
  for (int y = static_cast<int>(number(at, "ly1")); y <= static_cast<int>(number(at, "ly0"));
       ++y, ++rows) {
    bool dark = false;
    for (int x = static_cast<int>(number(at, "lx")) - 3;
         x <= static_cast<int>(number(at, "lx")) + 8; ++x)
      dark = dark || count_near(shot, x, y, 0.5, kWall, 40) > 0;
    wall_rows += dark;
  }
  EXPECT_GT(wall_rows, 0.9 * rows) << "the outer wall at the map's x_min (" << dir << "/live.png)";
  const int top = static_cast<int>(number(at, "top")) + 1;
  const cv::Rect map_area(0, top, static_cast<int>(number(at, "map_right")) - 1,
                          static_cast<int>(number(at, "map_bottom")) - top);
  const cv::Mat area = shot(map_area);
  EXPECT_GT(count_near(area, area.cols / 2.0, area.rows / 2.0, 1e5, kFree, 3), area.total() / 5)
      << "free space";
  auto [tx, ty] = page_point(truth.translation().x(), truth.translation().y());
  // The marker is where the truth is, within the localizer's error (0.15 m) and a few pixels.
  EXPECT_GT(count_near(shot, tx, ty, 8 + 0.15 * number(at, "scale"), kEstimate, 35), 40)
      << "estimate marker at the true pose (" << tx << ", " << ty << ")";

  // A tracking cloud is a few centimetres wide: zoom in on the estimate with the mouse wheel,
  // as a person would, to see it around the marker.
  for (int i = 0; i < 3; ++i) browser.wheel(number(at, "ex"), number(at, "ey"), -400);
  ASSERT_TRUE(browser.wait_for("raymcl.view.scale > " + std::to_string(4 * number(at, "scale")), 5))
      << "the wheel zooms";
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const tools::JsonValue zoomed = browser.evaluate(where);
  const cv::Mat close_up = decode_png(browser.screenshot_png(), dir + "/live_zoomed.png");
  ASSERT_FALSE(close_up.empty());
  EXPECT_GT(count_near(close_up, number(zoomed, "cx"), number(zoomed, "cy"), 60, kCloud, 35), 30)
      << "particle cloud around (" << number(zoomed, "cx") << ", " << number(zoomed, "cy") << ")";
  std::tie(tx, ty) = page_point(truth.translation().x(), truth.translation().y());
  EXPECT_GT(count_near(close_up, tx, ty, 8 + 0.15 * number(zoomed, "scale"), kEstimate, 35), 40)
      << "estimate marker at the true pose, zoomed in (" << tx << ", " << ty << ")";

  // Measured and simulated depth side by side, at the likelihood's 20x15 (their agreement is
  // test_web_server's DepthPairsAgreeAtTheEstimate).
  EXPECT_GT(number(at, "depth_pairs"), 100);
  EXPECT_EQ(browser.evaluate("document.getElementById('depth-simulated').width").as_number(), 20);
  EXPECT_FALSE(browser.evaluate("document.getElementById('depth-images').hidden").as_bool());
  EXPECT_EQ(browser.evaluate("raymcl.state.errors.join('; ')").as_string(), "") << "script errors";
}

TEST(WebBrowser, PoseDraggedInThePageReachesTheDaemonWhichLocalizesFromIt) {
  RAYMCL_REQUIRE_CHROMIUM(chromium);
  RAYMCL_REQUIRE_PRIVATE_NETWORK();
  const TestDir scratch("web_browser");
  const std::string dir = scratch.path();
  const SimulatedRun run = simulate_office_run(dir, 60);
  // The daemon waits for RAYMCL_INIT: no init flag.
  ChildProcess daemon(
      {program_path("raymcl-daemon"), "--config", source_path("maps/office/raymcl.yaml"),
       "--intrinsics", "320,240,262.5,262.5,159.5,119.5", "--particles", "500", "--lcm-url",
       kTestLcmUrl, "--quiet"},
      dir + "/daemon.log");
  ChildProcess web(web_command(kWebPort, {"--lcm-url", kTestLcmUrl}), dir + "/web.log");
  ASSERT_TRUE(wait_for_http(kWebPort)) << web.output();
  BusRecorder bus;
  Chromium browser(chromium, dir, kDebugPort);
  browser.navigate("http://127.0.0.1:8080/");
  ASSERT_TRUE(browser.wait_for("window.raymcl && raymcl.ready()", 30)) << browser.output();
  // The daemon is up and uninitialised.
  ASSERT_TRUE(wait_until([&] { return !bus.statuses().empty(); }, 30)) << daemon.output();
  EXPECT_EQ(bus.statuses().back().init_received, 0);

  // "Set pose", then press at the true start position and release towards its heading.
  const auto truth = service::read_tum(dir + "/gt.txt");
  const Pose3d T_body_cam =
      service::load_localizer_config(source_path("maps/office/raymcl.yaml")).T_body_cam;
  const Pose3d start = truth.front().T_map_cam * T_body_cam.inverse();
  const Eigen::Vector3d forward = start.linear().col(0);
  const double heading = std::atan2(forward.y(), forward.x());
  const tools::JsonValue p = browser.evaluate(
      "(() => { const [x, y] = raymcl.view.mapToPage(" + std::to_string(start.translation().x()) +
      ", " + std::to_string(start.translation().y()) + "); return {x, y}; })()");
  const double x0 = number(p, "x"), y0 = number(p, "y");
  const auto [bx, by] = element_centre(browser, "set-pose");
  browser.click(bx, by);
  ASSERT_TRUE(browser.wait_for("raymcl.view.poseMode", 5));
  browser.drag(x0, y0, x0 + 80 * std::cos(heading), y0 - 80 * std::sin(heading));

  ASSERT_TRUE(wait_until([&] { return !bus.inits().empty(); }, 10)) << web.output();
  const raymcl::init_t init = bus.inits().front();
  EXPECT_EQ(init.mode, raymcl::init_t::POSE);
  const Pose3d T_map_cam = make_pose({init.pos[0], init.pos[1], init.pos[2]},
                                     Eigen::Quaterniond(init.orientation[0], init.orientation[1],
                                                        init.orientation[2], init.orientation[3]));
  const Pose3d body = T_map_cam * T_body_cam.inverse();
  // One pixel of the fitted office map is about 4 cm.
  EXPECT_NEAR(body.translation().x(), start.translation().x(), 0.1);
  EXPECT_NEAR(body.translation().y(), start.translation().y(), 0.1);
  const Eigen::Vector3d init_forward = body.linear().col(0);
  EXPECT_NEAR(wrap_angle(std::atan2(init_forward.y(), init_forward.x()) - heading), 0.0,
              2.0 * M_PI / 180)
      << "heading of the drag";
  EXPECT_NEAR(body.linear().col(2).z(), 1.0, 1e-6) << "a level body";
  ASSERT_TRUE(browser.wait_for("raymcl.state.lastReply && raymcl.state.lastReply.ok", 5));

  // The daemon took it ...
  ASSERT_TRUE(wait_until(
      [&] { return !bus.statuses().empty() && bus.statuses().back().init_received == 1; }, 10));
  EXPECT_EQ(bus.statuses().back().init_rejected, 0);
  // ... and localizes the run from there.
  ChildProcess player({"lcm-logplayer", "-l", kTestLcmUrl, "-s", "1", dir + "/sim.lcm"},
                      dir + "/player.log");
  EXPECT_EQ(player.wait(30), 0) << player.output();
  std::this_thread::sleep_for(std::chrono::seconds(1));
  const auto estimates = bus.estimates();
  ASSERT_GE(estimates.size(), 40u) << daemon.output();
  std::vector<double> errors;
  for (const raymcl::estimate_t& e : estimates) {
    const Pose3d t = true_body_pose(truth, e.utime * 1e-6);
    errors.push_back(std::hypot(e.pos[0] - t.translation().x(), e.pos[1] - t.translation().y()));
  }
  std::sort(errors.begin(), errors.end());
  EXPECT_LT(errors[errors.size() / 2], 0.3) << "median error of the daemon after the page's pose";
  // The page shows it too.
  EXPECT_TRUE(browser.wait_for("raymcl.state.counts.estimate >= 40", 5));

  // "Global init" asks twice (it throws the estimate away), then publishes.
  const auto [gx, gy] = element_centre(browser, "global-init");
  browser.click(gx, gy);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(bus.inits().size(), 1u) << "one click must not re-initialise";
  browser.click(gx, gy);
  ASSERT_TRUE(wait_until([&] { return bus.inits().size() == 2; }, 10));
  EXPECT_EQ(bus.inits().back().mode, raymcl::init_t::GLOBAL);
  EXPECT_EQ(browser.evaluate("raymcl.state.errors.join('; ')").as_string(), "") << "script errors";
}

TEST(WebBrowser, RecordedRunPlaysAndJumpsWithItsSlider) {
  RAYMCL_REQUIRE_CHROMIUM(chromium);
  RAYMCL_REQUIRE_PRIVATE_NETWORK();
  const TestDir scratch("web_browser");
  const std::string dir = scratch.path();
  const SimulatedRun run = simulate_office_run(dir, 100);
  ChildProcess web(web_command(kWebPort, {"--log", dir + "/merged.lcm"}), dir + "/web.log");
  ASSERT_TRUE(wait_for_http(kWebPort)) << web.output();
  Chromium browser(chromium, dir, kDebugPort);
  browser.navigate("http://127.0.0.1:8080/");
  ASSERT_TRUE(browser.wait_for("window.raymcl && raymcl.ready() && raymcl.state.playback", 30));
  const double duration = browser.evaluate("raymcl.state.playback.duration").as_number();
  EXPECT_NEAR(duration, 9.9, 0.2);
  EXPECT_TRUE(browser.evaluate("document.getElementById('set-pose').disabled").as_bool())
      << "a recorded run cannot be re-initialised";

  // Pause, then click the slider at three quarters of its length: the page jumps there.
  const auto [px, py] = element_centre(browser, "play");
  browser.click(px, py);
  ASSERT_TRUE(browser.wait_for("raymcl.state.playback.playing === false", 5));
  const tools::JsonValue slider = browser.evaluate(
      "(() => { const r = document.getElementById('timeline').getBoundingClientRect(); "
      "return {left: r.left, width: r.width, y: r.top + r.height / 2}; })()");
  const double x = number(slider, "left") + 0.75 * number(slider, "width");
  browser.click(x, number(slider, "y"));
  ASSERT_TRUE(browser.wait_for(
      "Math.abs(raymcl.state.playback.t - 0.75 * raymcl.state.playback.duration) < 0.6", 10))
      << browser.evaluate("raymcl.state.playback.t").as_number();
  ASSERT_TRUE(browser.wait_for(
      "raymcl.state.particles && raymcl.state.depth && raymcl.state.estimate", 10));
  // The history up to the head: about three quarters of the run's 100 estimates.
  const double head_estimates = browser.evaluate("raymcl.state.samples.length").as_number();
  EXPECT_NEAR(head_estimates, 75, 8);
  const double t = browser.evaluate("raymcl.state.estimate.t").as_number();
  const Pose3d truth = true_body_pose(service::read_tum(dir + "/gt.txt"), t);
  // Zoom in on the estimate (the wheel), then find the truth and the cloud on the page.
  const tools::JsonValue e = browser.evaluate(
      "(() => { const [x, y] = raymcl.view.mapToPage(raymcl.state.estimate.x, "
      "raymcl.state.estimate.y); return {x, y}; })()");
  for (int i = 0; i < 3; ++i) browser.wheel(number(e, "x"), number(e, "y"), -400);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const tools::JsonValue at = browser.evaluate(
      "(() => { const v = raymcl.view, p = raymcl.state.particles; const [x, y] = v.mapToPage(" +
      std::to_string(truth.translation().x()) + ", " + std::to_string(truth.translation().y()) +
      "); let mx = 0, my = 0; for (let i = 0; i < p.n; ++i) { mx += p.xyyw[4 * i]; "
      "my += p.xyyw[4 * i + 1]; } const [cx, cy] = v.mapToPage(mx / p.n, my / p.n); "
      "return {x, y, cx, cy, scale: v.scale}; })()");
  const cv::Mat shot = decode_png(browser.screenshot_png(), dir + "/recorded.png");
  ASSERT_FALSE(shot.empty());
  EXPECT_GT(count_near(shot, number(at, "x"), number(at, "y"), 8 + 0.15 * number(at, "scale"),
                       kEstimate, 35),
            40)
      << "estimate marker at the true pose";
  EXPECT_GT(count_near(shot, number(at, "cx"), number(at, "cy"), 60, kCloud, 35), 30)
      << "particle cloud";

  // Play from there at 10x: it reaches the end and stops.
  browser.evaluate(
      "(() => { const s = document.getElementById('speed'); s.value = '10'; "
      "s.dispatchEvent(new Event('change')); })()");
  browser.click(px, py);
  EXPECT_TRUE(
      browser.wait_for("raymcl.state.playback.t >= raymcl.state.playback.duration - 0.01 && "
                       "!raymcl.state.playback.playing",
                       15));
  EXPECT_EQ(browser.evaluate("raymcl.state.errors.join('; ')").as_string(), "") << "script errors";
}
