// The parts of raymcl-web that need no sockets: client requests, per-client outboxes and rate
// caps, the binary and JSON messages the page reads, the pose conventions on the wire, and the
// HTTP routing (path traversal, Host and Origin checks).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "client_command.hpp"
#include "estimate_sample.hpp"
#include "http_routes.hpp"
#include "init_request.hpp"
#include "json_reader.hpp"
#include "outbox.hpp"
#include "rate_limiter.hpp"
#include "view_messages.hpp"
#include "web_assets.hpp"
#include "wire_pose.hpp"

using namespace raymcl;
using namespace raymcl::web;

namespace {

template <class T>
T read_le(const std::string& bytes, std::size_t offset) {
  T value;
  std::memcpy(&value, bytes.data() + offset, sizeof(T));
  return value;
}

OutMessagePtr msg(Stream s, const std::string& payload) { return make_message(s, payload); }

http::request<http::empty_body> request(http::verb verb, const std::string& target,
                                        const std::string& host = "127.0.0.1:8080") {
  http::request<http::empty_body> r(verb, target, 11);
  r.set(http::field::host, host);
  return r;
}

}  // namespace

TEST(ClientCommand, ParsesEachRequest) {
  web::Refusal why;
  auto c =
      parse_client_command(R"({"type":"init_pose","x":2.5,"y":-1,"yaw":1.57,"token":"t"})", why);
  ASSERT_TRUE(c) << why.message;
  const auto& pose = std::get<InitPoseCommand>(*c);
  EXPECT_EQ(pose.x, 2.5);
  EXPECT_EQ(pose.y, -1.0);
  EXPECT_EQ(pose.yaw, 1.57);
  EXPECT_EQ(pose.token, "t");
  EXPECT_TRUE(std::holds_alternative<InitGlobalCommand>(
      *parse_client_command(R"({"type":"init_global"})", why)));
  c = parse_client_command(R"({"type":"rates","particles":0.5})", why);
  ASSERT_TRUE(c);
  EXPECT_FALSE(std::get<RatesCommand>(*c).estimate_hz);
  EXPECT_EQ(*std::get<RatesCommand>(*c).particles_hz, 0.5);
  EXPECT_FALSE(std::get<PlayCommand>(*parse_client_command(R"({"type":"pause"})", why)).playing);
  EXPECT_EQ(std::get<SeekCommand>(*parse_client_command(R"({"type":"seek","t":12})", why)).t_s,
            12.0);
  EXPECT_EQ(
      std::get<SpeedCommand>(*parse_client_command(R"({"type":"speed","speed":4})", why)).speed,
      4.0);
}

TEST(ClientCommand, RefusesWithAReason) {
  const auto reason = [](const std::string& text) {
    web::Refusal why;
    EXPECT_FALSE(parse_client_command(text, why)) << text;
    EXPECT_FALSE(why.message.empty()) << text;
    return why.reason;
  };
  EXPECT_EQ(reason("hello"), "malformed_json");
  EXPECT_EQ(reason(R"({"type":"init_pose","x":[1]})"), "malformed_json") << "no nesting";
  EXPECT_EQ(reason("42"), "bad_message");
  EXPECT_EQ(reason(R"({"type":7})"), "bad_message");
  EXPECT_EQ(reason(R"({"type":"reboot"})"), "bad_message");
  EXPECT_EQ(reason(R"({"type":"init_pose","x":1,"y":2})"), "bad_field") << "no yaw";
  EXPECT_EQ(reason(R"({"type":"init_pose","x":1,"y":2,"yaw":0,"extra":1})"), "bad_field");
  EXPECT_EQ(reason(R"({"type":"init_pose","x":1e6,"y":2,"yaw":0})"), "bad_field");
  EXPECT_EQ(reason(R"({"type":"init_pose","x":1,"y":2,"yaw":"north"})"), "bad_field");
  EXPECT_EQ(reason(R"({"type":"init_global","token":5})"), "bad_field");
  EXPECT_EQ(reason(R"({"type":"speed","speed":0})"), "bad_field");
  EXPECT_EQ(reason(R"({"type":"seek","t":-1})"), "bad_field");
  EXPECT_EQ(reason(R"({"type":"rates","estimate":-3})"), "bad_field");
  web::Refusal why;
  parse_client_command(R"({"type":"init_pose","x":1,"y":2,"yaw":0,"\u0001evil\u0000":1})", why);
  for (const char ch : why.message) EXPECT_TRUE(ch >= ' ' && ch < 127) << "printable message";
}

TEST(TokenBucket, HoldsTheRateWithABurst) {
  TokenBucket bucket(10.0, 2.0);
  int taken = 0;
  for (int i = 0; i < 1000; ++i) taken += bucket.take(i * 0.001);  // 1000 tries in 1 s
  EXPECT_NEAR(taken, 12, 1) << "the burst of 2 and 10 per second";
  TokenBucket unlimited(0.0);
  for (int i = 0; i < 100; ++i) EXPECT_TRUE(unlimited.take(0.0));
}

TEST(Outbox, NewestStateReplacesAndStreamsAreCapped) {
  OutboxLimits limits;
  limits.rate_hz[static_cast<std::size_t>(Stream::kParticles)] = 2.0;
  limits.rate_hz[static_cast<std::size_t>(Stream::kEstimate)] = 10.0;
  limits.max_queued_estimates = 3;
  Outbox box(limits);
  EXPECT_EQ(box.offer(msg(Stream::kControl, "hello"), 0.0), Outbox::Offer::kQueued);
  EXPECT_EQ(box.offer(msg(Stream::kParticles, "cloud 1"), 0.0), Outbox::Offer::kQueued);
  // Unsent, a newer cloud takes its place (and its place in the queue).
  EXPECT_EQ(box.offer(msg(Stream::kParticles, "cloud 2"), 0.01), Outbox::Offer::kReplaced);
  EXPECT_EQ(box.queued_messages(), 2u);
  EXPECT_EQ(box.pop()->payload, "hello");
  EXPECT_EQ(box.pop()->payload, "cloud 2");
  // Sent: the next one waits for its rate (2 per second, burst 2, one token left).
  EXPECT_EQ(box.offer(msg(Stream::kParticles, "cloud 3"), 0.02), Outbox::Offer::kQueued);
  box.pop();
  EXPECT_EQ(box.offer(msg(Stream::kParticles, "cloud 4"), 0.03), Outbox::Offer::kRateLimited);
  EXPECT_EQ(box.offer(msg(Stream::kParticles, "cloud 5"), 0.6), Outbox::Offer::kQueued);
  box.pop();
  // Estimates queue, the oldest go when more than three wait.
  for (int i = 0; i < 3; ++i)
    EXPECT_EQ(box.offer(msg(Stream::kEstimate, "e" + std::to_string(i)), 1.0 + 0.1 * i),
              Outbox::Offer::kQueued);
  EXPECT_EQ(box.offer(msg(Stream::kEstimate, "e3"), 1.3), Outbox::Offer::kDroppedOldest);
  EXPECT_EQ(box.pop()->payload, "e1");
  EXPECT_GE(box.dropped(), 3);
  // A client asking for less gets less.
  box.set_rate(Stream::kEstimate, 1.0);
  EXPECT_EQ(box.rate(Stream::kEstimate), 1.0);
  // Control messages are never dropped; piling up beyond the byte cap means "too slow".
  OutboxLimits tiny;
  tiny.max_bytes = 100;
  Outbox slow(tiny);
  for (int i = 0; i < 10; ++i) slow.offer(msg(Stream::kControl, std::string(20, 'x')), 0.0);
  EXPECT_EQ(slow.queued_messages(), 10u);
  EXPECT_TRUE(slow.overflowed());
  EXPECT_EQ(slow.queued_bytes(), 200u);
}

TEST(Outbox, AStateNeverOvertakesAResetAndAnswersToASeekAreNotCapped) {
  OutboxLimits limits;
  limits.rate_hz[static_cast<std::size_t>(Stream::kParticles)] = 2.0;
  Outbox box(limits);
  // A seek's answer (reset, cloud) and, before the client read it, a second seek's: the newer
  // cloud must come after the second reset, or the page would wipe it.
  box.offer(msg(Stream::kControl, "reset 1"), 0.0);
  box.offer(msg(Stream::kParticles, "cloud 1"), 0.0);
  box.offer(msg(Stream::kControl, "reset 2"), 0.01);
  EXPECT_EQ(box.offer(msg(Stream::kParticles, "cloud 2"), 0.01), Outbox::Offer::kReplaced);
  ASSERT_EQ(box.queued_messages(), 3u);
  EXPECT_EQ(box.pop()->payload, "reset 1");
  EXPECT_EQ(box.pop()->payload, "reset 2");
  EXPECT_EQ(box.pop()->payload, "cloud 2");
  EXPECT_EQ(box.queued_bytes(), 0u);
  // The burst is spent: a capped cloud is dropped, an answer to a seek is not.
  box.offer(msg(Stream::kParticles, "cloud 3"), 0.02);
  box.pop();
  EXPECT_EQ(box.offer(msg(Stream::kParticles, "cloud 4"), 0.03), Outbox::Offer::kRateLimited);
  EXPECT_EQ(box.offer(make_message(Stream::kParticles, "cloud 5", true, true), 0.03),
            Outbox::Offer::kQueued);
  EXPECT_EQ(box.pop()->payload, "cloud 5");
}

TEST(WirePose, EstimateIsTheBodyAndInitCarriesTheCamera) {
  // The default mount: optical Z along body +X.
  Pose3d T_body_cam = Pose3d::Identity();
  T_body_cam.linear() = R_body_optical();
  const Pose3d body = level_body_pose(3.0, 4.0, 1.2, 0.5);
  EXPECT_NEAR(body_heading(body), 0.5, 1e-12);
  const Pose3d cam = camera_pose(body, T_body_cam);
  EXPECT_NEAR(camera_yaw(cam), 0.5, 1e-12) << "the camera looks where the body heads";
  const raymcl::init_t init = pose_init_request(body, T_body_cam, 42);
  EXPECT_EQ(init.mode, raymcl::init_t::POSE);
  EXPECT_EQ(init.utime, 42);
  const Pose3d sent = make_pose({init.pos[0], init.pos[1], init.pos[2]},
                                Eigen::Quaterniond(init.orientation[0], init.orientation[1],
                                                   init.orientation[2], init.orientation[3]));
  EXPECT_TRUE(sent.isApprox(init_wire_pose(body, T_body_cam), 1e-9));
  for (int i = 0; i < 6; ++i) EXPECT_EQ(init.sigma[i], 0.0) << "the configured spread";
  EXPECT_EQ(global_init_request(7).mode, raymcl::init_t::GLOBAL);

  raymcl::estimate_t e{};
  e.utime = 5;
  e.pos[0] = 1.0;
  e.pos[1] = 2.0;
  const Eigen::Quaterniond q(Eigen::AngleAxisd(-2.0, Eigen::Vector3d::UnitZ()));
  e.orientation[0] = q.w();
  e.orientation[1] = q.x();
  e.orientation[2] = q.y();
  e.orientation[3] = q.z();
  e.covariance[0][0] = 0.04;
  e.covariance[5][5] = 0.01;
  web::Refusal why;
  const auto s = estimate_sample(e, why);
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->heading, -2.0, 1e-12);
  EXPECT_EQ(s->cov_xx, 0.04);
  EXPECT_EQ(s->var_yaw, 0.01);
  e.orientation[0] = 0.0;
  e.orientation[3] = 0.0;
  EXPECT_FALSE(estimate_sample(e, why));
  EXPECT_EQ(why.reason, "bad_estimate");
  e.orientation[0] = 1.0;
  e.pos[0] = NAN;
  EXPECT_FALSE(estimate_sample(e, why));
}

TEST(ViewMessages, BinaryLayoutsAreWhatThePageReads) {
  raymcl::particles_t p{};
  p.utime = 2500000;
  p.total_particles = 10;
  p.n = 10;
  for (int i = 0; i < 10; ++i) {
    p.x.push_back(static_cast<float>(i));
    p.y.push_back(0.5f);
    p.z.push_back(1.0f);
    p.yaw.push_back(0.1f);
    p.weight.push_back(0.1f);
  }
  p.x[4] = NAN;  // dropped, not sent
  std::string bytes = particles_binary(p, 5);
  EXPECT_EQ(bytes[0], static_cast<char>(BinaryKind::kParticles));
  EXPECT_EQ(read_le<double>(bytes, 4), 2.5);
  EXPECT_EQ(read_le<std::uint32_t>(bytes, 12), 10u);
  const auto n = read_le<std::uint32_t>(bytes, 16);
  EXPECT_EQ(n, 4u) << "every second of ten, less the NaN one";
  EXPECT_EQ(bytes.size(), 20u + 16u * n);
  EXPECT_EQ(read_le<float>(bytes, 20), 0.0f);
  EXPECT_EQ(read_le<float>(bytes, 20 + 16), 2.0f);
  EXPECT_EQ(read_le<float>(bytes, 20 + 16 + 4), 0.5f);

  DepthPair pair;
  pair.utime = 1000000;
  pair.width = 2;
  pair.height = 1;
  pair.measured_m = {1.5f, NAN};
  pair.simulated_m = {1.25f, INFINITY};
  bytes = depth_binary(pair, 0.5, 8.0);
  EXPECT_EQ(bytes[0], static_cast<char>(BinaryKind::kDepth));
  EXPECT_EQ(read_le<std::uint16_t>(bytes, 12), 2);
  EXPECT_EQ(read_le<std::uint16_t>(bytes, 14), 1);
  EXPECT_EQ(read_le<float>(bytes, 16), 0.5f);
  EXPECT_EQ(read_le<std::uint32_t>(bytes, 24), 1u);
  EXPECT_EQ(read_le<std::uint16_t>(bytes, 28), 1500);
  EXPECT_EQ(read_le<std::uint16_t>(bytes, 30), 0) << "no return";
  EXPECT_EQ(read_le<std::uint16_t>(bytes, 32), 1250);
  EXPECT_EQ(read_le<std::uint16_t>(bytes, 34), 0) << "no hit";
  pair.simulated_m.clear();
  EXPECT_EQ(depth_binary(pair, 0.5, 8.0).size(), 28u + 4u) << "measured only";

  bytes = map_binary({{Eigen::Vector2d(0, 1), Eigen::Vector2d(2, 3)}}, 1.4);
  EXPECT_EQ(bytes[0], static_cast<char>(BinaryKind::kMap));
  EXPECT_EQ(read_le<float>(bytes, 4), 1.4f);
  EXPECT_EQ(read_le<std::uint32_t>(bytes, 8), 1u);
  EXPECT_EQ(read_le<float>(bytes, 12 + 12), 3.0f);
}

TEST(ViewMessages, JsonIsValidAndBusStringsArePrintable) {
  raymcl::status_t s{};
  s.utime = 3000000;
  s.frames_received = 12;
  s.n_reasons = 1;
  s.reason = {"bad\xff\x01size"};
  s.reason_count = {3};
  s.last_error = "zlib: \"stream\"\n\xc3";
  std::string error;
  const auto json = tools::parse_json(status_json(s), error);
  ASSERT_TRUE(json) << error << status_json(s);
  EXPECT_EQ(json->find("received")->as_number(), 12);
  EXPECT_EQ(json->find("reasons")->items()[0].items()[0].as_string(), "bad??size");
  EXPECT_EQ(json->find("last_error")->as_string(), "zlib: \"stream\"??");
  EstimateSample e;
  e.utime = 1500000;
  e.cov_xx = NAN;
  const auto est = tools::parse_json(estimate_json(e), error);
  ASSERT_TRUE(est) << error;
  EXPECT_TRUE(est->find("cxx")->is_null()) << "NaN becomes null";
  EXPECT_EQ(est->find("t")->as_number(), 1.5);
  const auto history = tools::parse_json(history_json({{1.0, 2.0, 3.0}}, {plot_sample(e)}), error);
  ASSERT_TRUE(history) << error;
  EXPECT_EQ(history->find("trajectory")->items()[0].items()[1].as_number(), 2.0);
}

TEST(HttpRoutes, ServesExactNamesAndChecksHostAndOrigin) {
  RouteContext ctx;
  ctx.stats_json = [] { return std::string("{}"); };
  RouteResult r = route_request(request(http::verb::get, "/"), ctx);
  EXPECT_EQ(r.response.result(), http::status::ok);
  EXPECT_EQ(std::string(r.response[http::field::content_type]), "text/html; charset=utf-8");
  EXPECT_EQ(route_request(request(http::verb::get, "/?token=x"), ctx).response.result(),
            http::status::ok);
  for (const char* path :
       {"/../index.html", "/%2e%2e/etc/passwd", "/www/index.html", "/index.html/", "/INDEX.HTML"})
    EXPECT_EQ(route_request(request(http::verb::get, path), ctx).refusal, "not_found") << path;
  EXPECT_EQ(route_request(request(http::verb::post, "/"), ctx).refusal, "bad_method");
  EXPECT_EQ(route_request(request(http::verb::get, "/", "attacker.example"), ctx).refusal,
            "bad_host");
  for (const char* host :
       {"localhost:8080", "127.0.0.1", "127.3.4.5:80", "[::1]:8080", "localhost"})
    EXPECT_TRUE(is_local_host_header(host)) << host;
  for (const char* host : {"", "10.0.0.1", "localhost.evil.example", "[::2]", "127.0.0.1.nip.io"})
    EXPECT_FALSE(is_local_host_header(host)) << host;
  ctx.allow_remote = true;
  EXPECT_EQ(route_request(request(http::verb::get, "/", "robot.local:8080"), ctx).response.result(),
            http::status::ok);

  auto upgrade = request(http::verb::get, "/ws");
  upgrade.set(http::field::connection, "Upgrade");
  upgrade.set(http::field::upgrade, "websocket");
  upgrade.set(http::field::sec_websocket_key, "dGhlIHNhbXBsZSBub25jZQ==");
  upgrade.set(http::field::sec_websocket_version, "13");
  EXPECT_TRUE(route_request(upgrade, ctx).upgrade);
  upgrade.set(http::field::origin, "http://127.0.0.1:8080");
  EXPECT_TRUE(route_request(upgrade, ctx).upgrade);
  upgrade.set(http::field::origin, "http://evil.example");
  EXPECT_EQ(route_request(upgrade, ctx).refusal, "bad_origin");
  upgrade.erase(http::field::origin);
  ctx.clients_open = ctx.max_clients;
  EXPECT_EQ(route_request(upgrade, ctx).refusal, "too_many_clients");
  EXPECT_NE(find_web_asset("/app.js"), nullptr);
  EXPECT_EQ(find_web_asset("app.js"), nullptr);
}
