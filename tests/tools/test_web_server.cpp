// raymcl-web over real sockets (issue 18): its command line, the page and its refusals, hostile
// HTTP and WebSocket input (malformed, oversized, floods, many connections: refused, counted,
// bounded memory, the server keeps serving), the protocol (estimates at the bus's rate,
// per-client rate caps, token and read-only), bad messages on the bus, and a recorded run.
// Each test runs in its own network namespace (LCM multicast and the port stay inside).
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <lcm/lcm-cpp.hpp>
#include <thread>

#include "program_runner.hpp"
#include "raymcl/estimate_t.hpp"
#include "raymcl/init_t.hpp"
#include "raymcl/particles_t.hpp"
#include "raymcl/service/tum_trajectory.hpp"
#include "test_support.hpp"
#include "web_test_support.hpp"

using namespace raymcl;
using namespace raymcl::test;

namespace {

constexpr int kPort = 8080;

/// Counts messages of a type on a WebSocket for `seconds`.
int count_type(WebSocketClient& ws, const std::string& type, double seconds) {
  int n = 0;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    const double left =
        std::chrono::duration<double>(end - std::chrono::steady_clock::now()).count();
    const auto m = ws.read(std::max(0.01, left));
    if (!m) {
      if (!ws.open()) break;
      continue;
    }
    if (m->text && m->data.find("\"type\":\"" + type + "\"") != std::string::npos) ++n;
  }
  return n;
}

double rejected(int port, const std::string& reason) {
  const auto stats = server_stats(port);
  return stats ? json_at(*stats, "rejected." + reason) : -1;
}

/// A server for a test, stopped at its end (SIGINT: it must exit cleanly, 0).
struct Server {
  Server(const std::string& dir, const std::vector<std::string>& extra)
      : process(web_command(kPort, extra), dir + "/web.log") {
    up = wait_for_http(kPort);
  }
  ChildProcess process;
  bool up = false;
};

}  // namespace

TEST(WebServer, BadArgumentsAndFiles) {
  const TestDir dir("web_server");
  const auto run = [&](const std::string& args) {
    return run_program("raymcl-web", args, dir.path());
  };
  const std::string office = " --map " + source_path("maps/office/office.ply");
  expect_one_line_error(run(""), "raymcl-web", 2, "no map given", "no map");
  expect_one_line_error(run(office + " --bind 0.0.0.0"), "raymcl-web", 2, "--allow-remote",
                        "remote bind");
  expect_one_line_error(run(office + " --bind nowhere"), "raymcl-web", 2, "--bind", "bad address");
  expect_one_line_error(run(office + " --port 70000"), "raymcl-web", 2, "--port", "port");
  expect_one_line_error(run(office + " --estimate-rate 0"), "raymcl-web", 2, "--estimate-rate",
                        "rate");
  expect_one_line_error(run(office + " --token 'a b'"), "raymcl-web", 2, "--token", "token");
  expect_one_line_error(run(office + " --log x.lcm --token t"), "raymcl-web", 2, "--token",
                        "log+token");
  expect_one_line_error(run(office + " --frobnicate"), "raymcl-web", 2, "frobnicate",
                        "unknown flag");
  expect_one_line_error(run(" --map /nonexistent.ply"), "raymcl-web", 1, "/nonexistent.ply",
                        "missing map");
  expect_one_line_error(run(" --config /nonexistent.yaml"), "raymcl-web", 1, "/nonexistent.yaml",
                        "missing config");
  expect_one_line_error(run(office + " --log /nonexistent.lcm"), "raymcl-web", 1,
                        "/nonexistent.lcm", "missing log");
  std::ofstream(dir / "junk.lcm") << "not an LCM log at all";
  expect_one_line_error(run(office + " --log " + (dir / "junk.lcm")), "raymcl-web", 1, "junk.lcm",
                        "junk log");
  const auto help = run("--help");
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("--read-only"), std::string::npos);
}

TEST(WebServer, ServesThePageAndRefusesEverythingElse) {
  RAYMCL_REQUIRE_PRIVATE_NETWORK();
  const TestDir dir("web_server");
  Server server(dir.path(), {});
  ASSERT_TRUE(server.up) << server.process.output();

  HttpReply r = http_get(kPort, "/");
  EXPECT_EQ(r.status, 200);
  EXPECT_NE(r.headers.find("text/html"), std::string::npos);
  EXPECT_NE(r.body.find("<canvas id=\"map\""), std::string::npos);
  EXPECT_NE(r.headers.find("Content-Security-Policy"), std::string::npos);
  for (const char* file :
       {"/app.js", "/map_view.js", "/protocol.js", "/plot.js", "/depth_view.js"}) {
    r = http_get(kPort, file);
    EXPECT_EQ(r.status, 200) << file;
    EXPECT_NE(r.headers.find("text/javascript"), std::string::npos) << file;
  }
  r = http_get(kPort, "/", "HEAD");
  EXPECT_EQ(r.status, 200);
  EXPECT_TRUE(r.body.empty());
  EXPECT_EQ(http_get(kPort, "/", "POST").status, 405);
  EXPECT_EQ(http_get(kPort, "/", "DELETE").status, 405);
  EXPECT_EQ(http_get(kPort, "/nothing.html").status, 404);
  // Path traversal gets nowhere: files are served by exact name, from the binary.
  for (const char* path :
       {"/../../../../etc/passwd", "/%2e%2e/%2e%2e/etc/passwd", "/..%2f..%2fetc%2fpasswd",
        "//etc/passwd", "/app.js/../../../etc/passwd", "/./index.html", "/index.html%00.js"}) {
    r = http_get(kPort, path);
    EXPECT_EQ(r.status, 404) << path;
    EXPECT_EQ(r.body.find("root:"), std::string::npos) << path;
  }
  // A page loaded under another name (DNS rebinding) and other sites' WebSockets are refused.
  auto raw = raw_exchange(kPort, "GET / HTTP/1.1\r\nHost: evil.example:8080\r\n\r\n");
  ASSERT_TRUE(raw);
  EXPECT_EQ(parse_http_reply(*raw).status, 403);
  EXPECT_THROW(WebSocketClient("127.0.0.1", kPort, "/ws", "http://evil.example"),
               std::runtime_error);
  EXPECT_NO_THROW(WebSocketClient("127.0.0.1", kPort, "/ws", "http://127.0.0.1:8080"));
  raw = raw_exchange(kPort, "GET /ws HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n");
  EXPECT_EQ(parse_http_reply(*raw).status, 400) << "/ws without an upgrade";

  EXPECT_GE(rejected(kPort, "not_found"), 8);
  EXPECT_GE(rejected(kPort, "bad_method"), 2);
  EXPECT_GE(rejected(kPort, "bad_host"), 1);
  EXPECT_GE(rejected(kPort, "bad_origin"), 1);
  EXPECT_EQ(server.process.stop(SIGINT), 0) << server.process.output();
}

TEST(WebServer, HostileHttpIsRefusedAndCountedAndTheServerKeepsServing) {
  RAYMCL_REQUIRE_PRIVATE_NETWORK();
  const TestDir dir("web_server");
  Server server(dir.path(), {"--request-timeout", "1"});
  ASSERT_TRUE(server.up) << server.process.output();

  const auto status_of = [](const std::string& request) {
    const auto raw = raw_exchange(kPort, request);
    return raw ? parse_http_reply(*raw).status : -2;
  };
  EXPECT_EQ(status_of("GARBAGE\r\n\r\n"), 400);
  EXPECT_EQ(status_of("GET / HTTP/9.9\r\nHost: 127.0.0.1\r\n\r\n"), 400);
  EXPECT_EQ(status_of("GET / HTTP/1.1\r\nHost 127.0.0.1\r\n\r\n"), 400) << "header without a colon";
  EXPECT_EQ(status_of(std::string("\x16\x03\x01\x02\x00\x01\x00\x01\xfc\x03\x03", 11) +
                      std::string(500, '\xff')),
            400)
      << "a TLS hello";
  EXPECT_EQ(status_of("GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Big: " + std::string(64 * 1024, 'a') +
                      "\r\n\r\n"),
            431);
  EXPECT_EQ(status_of("GET /" + std::string(20000, 'a') + " HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n"),
            431);
  std::string many_headers = "GET / HTTP/1.1\r\nHost: 127.0.0.1\r\n";
  for (int i = 0; i < 2000; ++i) many_headers += "X-" + std::to_string(i) + ": 1\r\n";
  EXPECT_EQ(status_of(many_headers + "\r\n"), 431);
  EXPECT_EQ(status_of("GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: 100\r\n\r\n" +
                      std::string(100, 'x')),
            413);
  EXPECT_EQ(
      status_of(
          "GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: 99999999999999999999\r\n\r\n"),
      400);
  EXPECT_EQ(
      status_of(
          "GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nTransfer-Encoding: chunked\r\n\r\nffffffff\r\n"),
      413);
  // A request that never finishes is dropped after --request-timeout (slowloris).
  const auto t0 = std::chrono::steady_clock::now();
  const auto slow = raw_exchange(kPort, "GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Slow: ", 10.0);
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(slow);
  EXPECT_TRUE(slow->empty());
  EXPECT_LT(waited, 5.0) << "the server closed the half-sent request";

  // Still serving, everything counted.
  EXPECT_EQ(http_get(kPort, "/").status, 200);
  EXPECT_GE(rejected(kPort, "bad_request"), 5);
  EXPECT_GE(rejected(kPort, "header_too_large"), 3);
  EXPECT_GE(rejected(kPort, "body_too_large"), 2);
  EXPECT_GE(rejected(kPort, "request_timeout"), 1);
  EXPECT_EQ(server.process.stop(SIGINT), 0) << server.process.output();
}

TEST(WebServer, ConnectionFloodIsRefusedWithBoundedMemory) {
  RAYMCL_REQUIRE_PRIVATE_NETWORK();
  const TestDir dir("web_server");
  Server server(dir.path(), {"--max-connections", "32", "--max-clients", "4"});
  ASSERT_TRUE(server.up) << server.process.output();
  const double rss_before = json_at(*server_stats(kPort), "rss_kb");

  // 600 idle connections: the server holds at most 32, closes the rest at once.
  std::vector<int> sockets;
  for (int i = 0; i < 600; ++i) {
    const int fd = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(kPort);
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (fd >= 0 && connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0)
      sockets.push_back(fd);
    else if (fd >= 0)
      close(fd);
  }
  EXPECT_GT(sockets.size(), 500u);
  ASSERT_TRUE(wait_until([&] { return rejected(kPort, "too_many_connections") >= 500; }, 20))
      << rejected(kPort, "too_many_connections");
  // Too many viewers: the fifth WebSocket gets 503.
  for (int fd : sockets) close(fd);
  sockets.clear();
  ASSERT_TRUE(wait_until(
      [&] {
        auto s = server_stats(kPort);
        return s && json_at(*s, "connections_open") <= 1;
      },
      20));
  std::vector<std::unique_ptr<WebSocketClient>> viewers;
  for (int i = 0; i < 4; ++i)
    viewers.push_back(std::make_unique<WebSocketClient>("127.0.0.1", kPort, "/ws"));
  EXPECT_THROW(WebSocketClient("127.0.0.1", kPort, "/ws"), std::runtime_error);
  EXPECT_GE(rejected(kPort, "too_many_clients"), 1);
  for (auto& v : viewers)
    EXPECT_TRUE(v->read_type("hello", 5)) << "the admitted viewers are served";
  viewers.clear();

  const auto stats = server_stats(kPort);
  ASSERT_TRUE(stats);
  EXPECT_LT(json_at(*stats, "rss_kb") - rss_before, 30 * 1024) << "resident memory growth (kB)";
  EXPECT_EQ(http_get(kPort, "/").status, 200);
  EXPECT_EQ(server.process.stop(SIGINT), 0) << server.process.output();
}

TEST(WebServer, HostileWebSocketInputIsRejectedAndCounted) {
  RAYMCL_REQUIRE_PRIVATE_NETWORK();
  const TestDir dir("web_server");
  Server server(dir.path(), {});
  ASSERT_TRUE(server.up) << server.process.output();
  WebSocketClient ws("127.0.0.1", kPort, "/ws");
  ASSERT_TRUE(ws.read_type("hello", 10));
  const auto error_for = [&](const std::string& text, bool as_text = true) -> std::string {
    ws.send(text, as_text);
    const auto reply = ws.read_type("error", 5);
    return reply && reply->find("message") ? reply->find("message")->as_string() : "(no reply)";
  };
  EXPECT_EQ(error_for("not json").rfind("malformed_json", 0), 0u);
  EXPECT_EQ(error_for("{\"type\":\"init_pose\",\"x\":").rfind("malformed_json", 0), 0u);
  EXPECT_EQ(error_for("[1,2,3]").rfind("bad_message", 0), 0u);
  EXPECT_EQ(error_for("{\"x\":1}").rfind("bad_message", 0), 0u);
  EXPECT_EQ(error_for("{\"type\":\"launch_missiles\"}").rfind("bad_message", 0), 0u);
  EXPECT_EQ(
      error_for("{\"type\":\"init_pose\",\"x\":\"a\",\"y\":0,\"yaw\":0}").rfind("bad_field", 0),
      0u);
  EXPECT_EQ(
      error_for("{\"type\":\"init_pose\",\"x\":1e300,\"y\":0,\"yaw\":0}").rfind("bad_field", 0),
      0u);
  EXPECT_EQ(
      error_for("{\"type\":\"init_pose\",\"x\":1,\"y\":0,\"yaw\":0,\"z\":9}").rfind("bad_field", 0),
      0u);
  EXPECT_EQ(
      error_for("{\"type\":\"init_pose\",\"x\":{\"a\":[[[[1]]]]}}").rfind("malformed_json", 0), 0u);
  EXPECT_EQ(error_for("{\"type\":\"seek\",\"t\":1}").rfind("playback", 0), 0u) << "not a recording";
  EXPECT_EQ(error_for(std::string("\x01\x02\x03", 3), false).rfind("binary_message", 0), 0u);
  // Deep nesting costs nothing: refused at the second level.
  EXPECT_EQ(error_for(std::string(2000, '[') + std::string(2000, ']')).rfind("malformed_json", 0),
            0u);

  // A flood: messages beyond 20/s are dropped and counted; a sustained one is disconnected.
  for (int i = 0; i < 400 && ws.open(); ++i) ws.send("{\"type\":\"rates\",\"estimate\":5}");
  ASSERT_TRUE(wait_until([&] { return rejected(kPort, "flood") >= 200; }, 10))
      << rejected(kPort, "flood");
  EXPECT_TRUE(wait_until([&] { return rejected(kPort, "flood_closed") >= 1; }, 10));

  // Oversized: the connection is closed (1009), counted.
  WebSocketClient big("127.0.0.1", kPort, "/ws");
  ASSERT_TRUE(big.read_type("hello", 10));
  big.send("{\"type\":\"rates\",\"pad\":\"" + std::string(100000, 'x') + "\"}");
  EXPECT_TRUE(wait_until([&] { return !big.read(0.2) && !big.open(); }, 10));
  EXPECT_TRUE(wait_until([&] { return rejected(kPort, "message_too_large") >= 1; }, 5));

  // Frames that break the protocol (a client frame must be masked; a reserved opcode).
  WebSocketClient raw("127.0.0.1", kPort, "/ws");
  ASSERT_TRUE(raw.read_type("hello", 10));
  raw.send_raw(std::string("\x81\x05hello", 7));
  EXPECT_TRUE(wait_until([&] { return !raw.read(0.2) && !raw.open(); }, 10));
  WebSocketClient reserved("127.0.0.1", kPort, "/ws");
  ASSERT_TRUE(reserved.read_type("hello", 10));
  reserved.send_raw(std::string("\x83\x80\x01\x02\x03\x04", 6));
  EXPECT_TRUE(wait_until([&] { return !reserved.read(0.2) && !reserved.open(); }, 10));
  EXPECT_TRUE(wait_until([&] { return rejected(kPort, "bad_frame") >= 2; }, 5));

  // The server is fine: a new viewer gets its hello, the page still loads.
  WebSocketClient after("127.0.0.1", kPort, "/ws");
  EXPECT_TRUE(after.read_type("hello", 10));
  EXPECT_EQ(http_get(kPort, "/").status, 200);
  EXPECT_EQ(server.process.stop(SIGINT), 0) << server.process.output();
}

TEST(WebServer, DeliversEstimatesAtTheBusRateAndCapsEachClient) {
  RAYMCL_REQUIRE_PRIVATE_NETWORK();
  const TestDir dir("web_server");
  const SimulatedRun run = simulate_office_run(dir.path(), 100);
  Server server(dir.path(), {"--lcm-url", kTestLcmUrl});
  ASSERT_TRUE(server.up) << server.process.output();
  WebSocketClient full("127.0.0.1", kPort, "/ws");
  WebSocketClient slow("127.0.0.1", kPort, "/ws");
  ASSERT_TRUE(full.read_type("hello", 10));
  ASSERT_TRUE(slow.read_type("hello", 10));
  // A slow link asks for 2 estimates and half a cloud per second.
  slow.send("{\"type\":\"rates\",\"estimate\":2,\"particles\":0.5}");
  ChildProcess player({"lcm-logplayer", "-l", kTestLcmUrl, "-s", "1", dir / "merged.lcm"},
                      dir / "player.log");
  ASSERT_TRUE(full.read_type("estimate", 10)) << server.process.output() << player.output();
  // Both clients read concurrently for 5 s of the 10 Hz run.
  int full_count = 0, slow_count = 0, slow_clouds = 0;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (std::chrono::steady_clock::now() < end) {
    if (auto m = full.read(0.02);
        m && m->text && m->data.find("\"type\":\"estimate\"") != std::string::npos)
      ++full_count;
    if (auto m = slow.read(0.02)) {
      if (m->text && m->data.find("\"type\":\"estimate\"") != std::string::npos) ++slow_count;
      if (!m->text && !m->data.empty() && m->data[0] == 3) ++slow_clouds;
    }
  }
  EXPECT_NEAR(full_count / 5.0, 10.0, 1.5) << "estimates per second, uncapped client";
  EXPECT_NEAR(slow_count / 5.0, 2.0, 0.7) << "estimates per second, rate-capped client";
  EXPECT_LE(slow_clouds, 4) << "particle clouds in 5 s at 0.5/s";
  const auto stats = server_stats(kPort);
  ASSERT_TRUE(stats);
  EXPECT_GT(json_at(*stats, "messages_dropped"), 20) << "what the capped client was not sent";
  EXPECT_EQ(server.process.stop(SIGINT), 0) << server.process.output();
}

TEST(WebServer, DepthPairsAgreeAtTheEstimate) {
  // The simulated image is cast from the estimate's body pose through the config's T_body_cam
  // (RAYMCL_ESTIMATE carries the body pose): where the localizer tracks, it matches the frame.
  RAYMCL_REQUIRE_PRIVATE_NETWORK();
  const TestDir dir("web_server");
  const SimulatedRun run = simulate_office_run(dir.path(), 60);
  Server server(dir.path(), {"--lcm-url", kTestLcmUrl, "--depth-rate", "5"});
  ASSERT_TRUE(server.up) << server.process.output();
  WebSocketClient ws("127.0.0.1", kPort, "/ws");
  ASSERT_TRUE(ws.read_type("hello", 10));
  ChildProcess player({"lcm-logplayer", "-l", kTestLcmUrl, "-s", "1", dir / "merged.lcm"},
                      dir / "player.log");
  std::vector<double> medians;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(8);
  while (std::chrono::steady_clock::now() < end) {
    const auto m = ws.read(0.5);
    if (!m || m->text || m->data.size() < 28 || m->data[0] != 4) continue;
    std::uint16_t w = 0, h = 0;
    std::uint32_t flags = 0;
    std::memcpy(&w, m->data.data() + 12, 2);
    std::memcpy(&h, m->data.data() + 14, 2);
    std::memcpy(&flags, m->data.data() + 24, 4);
    ASSERT_EQ(w, 20);
    ASSERT_EQ(h, 15);
    if (!(flags & 1)) continue;  // measured only: its estimate had not come
    ASSERT_EQ(m->data.size(), 28u + 4u * w * h);
    std::vector<double> diffs;
    for (int i = 0; i < w * h; ++i) {
      std::uint16_t measured = 0, simulated = 0;
      std::memcpy(&measured, m->data.data() + 28 + 2 * i, 2);
      std::memcpy(&simulated, m->data.data() + 28 + 2 * (w * h + i), 2);
      if (measured > 0 && simulated > 0)
        diffs.push_back(std::abs(1000.0 / measured - 1000.0 / simulated));
    }
    ASSERT_GT(diffs.size(), 100u);
    std::sort(diffs.begin(), diffs.end());
    medians.push_back(diffs[diffs.size() / 2]);
  }
  ASSERT_GE(medians.size(), 10u) << server.process.output();
  std::sort(medians.begin(), medians.end());
  EXPECT_LT(medians[medians.size() / 2], 0.03)
      << "median over pairs of the median |1/d measured - 1/d simulated| (1/m)";
  EXPECT_EQ(server.process.stop(SIGINT), 0) << server.process.output();
}

TEST(WebServer, InitNeedsTheTokenAndIsRefusedWhenReadOnly) {
  RAYMCL_REQUIRE_PRIVATE_NETWORK();
  const TestDir dir("web_server");
  BusRecorder bus;
  // Multicast comes back within milliseconds; a second is plenty for what was published.
  const auto drain = [] { std::this_thread::sleep_for(std::chrono::seconds(1)); };
  {
    Server server(dir.path(), {"--lcm-url", kTestLcmUrl, "--token", "s3cret"});
    ASSERT_TRUE(server.up) << server.process.output();
    WebSocketClient ws("127.0.0.1", kPort, "/ws");
    const auto hello = ws.read_type("hello", 10);
    ASSERT_TRUE(hello);
    EXPECT_TRUE(hello->find("token_required")->as_bool());
    const auto reply = [&](const std::string& msg) {
      ws.send(msg);
      return ws.read_type("init_pose", 5);
    };
    auto r = reply("{\"type\":\"init_pose\",\"x\":2,\"y\":6,\"yaw\":0}");
    ASSERT_TRUE(r);
    EXPECT_FALSE(r->find("ok")->as_bool());
    r = reply("{\"type\":\"init_pose\",\"x\":2,\"y\":6,\"yaw\":0,\"token\":\"s3creT\"}");
    ASSERT_TRUE(r);
    EXPECT_FALSE(r->find("ok")->as_bool());
    drain();
    EXPECT_TRUE(bus.inits().empty()) << "nothing published without the token";
    r = reply("{\"type\":\"init_pose\",\"x\":2,\"y\":6.5,\"yaw\":1.5707963,\"token\":\"s3cret\"}");
    ASSERT_TRUE(r);
    EXPECT_TRUE(r->find("ok")->as_bool()) << r->find("message")->as_string();
    drain();
    const auto inits = bus.inits();
    ASSERT_EQ(inits.size(), 1u);
    EXPECT_EQ(inits[0].mode, raymcl::init_t::POSE);
    EXPECT_NEAR(inits[0].pos[0], 2.0, 1e-9);
    EXPECT_NEAR(inits[0].pos[1], 6.5, 1e-9);
    // Published at most twice a second, whoever asks.
    int refused = 0;
    for (int i = 0; i < 6; ++i) {
      ws.send("{\"type\":\"init_global\",\"token\":\"s3cret\"}");
      const auto g = ws.read_type("init_global", 5);
      ASSERT_TRUE(g);
      refused += !g->find("ok")->as_bool();
    }
    EXPECT_GE(refused, 3);
    EXPECT_GE(rejected(kPort, "bad_token"), 2);
    EXPECT_GE(rejected(kPort, "init_rate"), 3);
    EXPECT_EQ(server.process.stop(SIGINT), 0);
  }
  {
    Server server(dir.path(), {"--lcm-url", kTestLcmUrl, "--read-only"});
    ASSERT_TRUE(server.up) << server.process.output();
    WebSocketClient ws("127.0.0.1", kPort, "/ws");
    const auto hello = ws.read_type("hello", 10);
    ASSERT_TRUE(hello);
    EXPECT_TRUE(hello->find("read_only")->as_bool());
    drain();  // what the first server published
    bus.clear();
    ws.send("{\"type\":\"init_global\"}");
    const auto r = ws.read_type("init_global", 5);
    ASSERT_TRUE(r);
    EXPECT_FALSE(r->find("ok")->as_bool());
    EXPECT_NE(r->find("message")->as_string().find("read-only"), std::string::npos);
    drain();
    EXPECT_TRUE(bus.inits().empty());
    EXPECT_EQ(server.process.stop(SIGINT), 0);
  }
}

TEST(WebServer, BadBusMessagesAreCountedAndSkipped) {
  RAYMCL_REQUIRE_PRIVATE_NETWORK();
  const TestDir dir("web_server");
  Server server(dir.path(), {"--lcm-url", kTestLcmUrl});
  ASSERT_TRUE(server.up) << server.process.output();
  WebSocketClient ws("127.0.0.1", kPort, "/ws");
  ASSERT_TRUE(ws.read_type("hello", 10));
  lcm::LCM bus(kTestLcmUrl);
  raymcl::estimate_t good{};
  good.utime = 1000000;
  good.pos[0] = 5.0;
  good.pos[1] = 7.0;
  good.pos[2] = 1.4;
  good.orientation[0] = 1.0;
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(good.getEncodedSize()));
  good.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  // Truncated, a wrong fingerprint, a zero quaternion, a particle cloud claiming 2^31 entries,
  // a frame of garbage, a status with a huge string length.
  bus.publish("RAYMCL_ESTIMATE", bytes.data(), static_cast<unsigned>(bytes.size() / 2));
  auto wrong = bytes;
  wrong[0] ^= 0x55;
  bus.publish("RAYMCL_ESTIMATE", wrong.data(), static_cast<unsigned>(wrong.size()));
  raymcl::estimate_t zero = good;
  zero.orientation[0] = 0.0;
  std::vector<std::uint8_t> zero_bytes(static_cast<std::size_t>(zero.getEncodedSize()));
  zero.encode(zero_bytes.data(), 0, static_cast<int>(zero_bytes.size()));
  bus.publish("RAYMCL_ESTIMATE", zero_bytes.data(), static_cast<unsigned>(zero_bytes.size()));
  std::vector<std::uint8_t> claim(64, 0);
  const std::int64_t hash = raymcl::particles_t::getHash();
  for (int k = 0; k < 8; ++k) claim[k] = static_cast<std::uint8_t>(hash >> (56 - 8 * k));
  claim[8 + 8 + 4] = 0x7f;  // n = 0x7fffffff after utime and total_particles
  claim[8 + 8 + 5] = claim[8 + 8 + 6] = claim[8 + 8 + 7] = 0xff;
  bus.publish("RAYMCL_PARTICLES", claim.data(), static_cast<unsigned>(claim.size()));
  std::vector<std::uint8_t> garbage(5000, 0xab);
  bus.publish("KINECT_FRAME", garbage.data(), static_cast<unsigned>(garbage.size()));
  bus.publish("RAYMCL_STATUS", garbage.data(), static_cast<unsigned>(garbage.size()));
  // ... and then a good estimate, which the page gets.
  bus.publish("RAYMCL_ESTIMATE", bytes.data(), static_cast<unsigned>(bytes.size()));
  const auto e = ws.read_type("estimate", 10);
  ASSERT_TRUE(e) << server.process.output();
  EXPECT_NEAR(e->find("x")->as_number(), 5.0, 1e-6);
  const auto stats = server_stats(kPort);
  ASSERT_TRUE(stats);
  EXPECT_EQ(json_at(*stats, "bus.rejected.truncated") + json_at(*stats, "bus.rejected.bad_hash") +
                json_at(*stats, "bus.rejected.bad_estimate") +
                json_at(*stats, "bus.rejected.claimed_size"),
            6)
      << http_get(kPort, "/stats").body;
  EXPECT_EQ(server.process.stop(SIGINT), 0) << server.process.output();
}

TEST(WebServer, RecordedRunPlaysSeeksAndReachesItsEnd) {
  RAYMCL_REQUIRE_PRIVATE_NETWORK();
  const TestDir dir("web_server");
  const SimulatedRun run = simulate_office_run(dir.path(), 100);
  Server server(dir.path(), {"--log", dir / "merged.lcm"});
  ASSERT_TRUE(server.up) << server.process.output();
  WebSocketClient ws("127.0.0.1", kPort, "/ws");
  const auto hello = ws.read_type("hello", 10);
  ASSERT_TRUE(hello);
  EXPECT_EQ(hello->find("mode")->as_string(), "log");
  EXPECT_TRUE(hello->find("read_only")->as_bool());
  EXPECT_EQ(json_at(*hello, "log.estimates"), 100);
  EXPECT_EQ(json_at(*hello, "log.frames"), 100);
  EXPECT_NEAR(json_at(*hello, "log.duration"), 9.9, 0.01);
  // It plays at 1x from the start.
  EXPECT_GE(count_type(ws, "estimate", 2.0), 15);
  // A jump: the history up to there, in one message.
  ws.send("{\"type\":\"seek\",\"t\":5.0}");
  ASSERT_TRUE(ws.read_type("reset", 5));
  const auto history = ws.read_type("history", 5);
  ASSERT_TRUE(history);
  EXPECT_NEAR(static_cast<double>(history->find("samples")->items().size()), 51, 1);
  EXPECT_GE(history->find("trajectory")->items().size(), 40u);
  // Fast to the end, where it stops.
  ws.send("{\"type\":\"speed\",\"speed\":20}");
  bool at_end = false;
  for (int i = 0; i < 100 && !at_end; ++i) {
    const auto p = ws.read_type("playback", 5);
    ASSERT_TRUE(p);
    at_end = !p->find("playing")->as_bool() && p->find("t")->as_number() >= 9.89;
  }
  EXPECT_TRUE(at_end);
  // A recorded run publishes nothing.
  ws.send("{\"type\":\"init_global\"}");
  const auto refused = ws.read_type("init_global", 5);
  ASSERT_TRUE(refused);
  EXPECT_FALSE(refused->find("ok")->as_bool());
  EXPECT_EQ(server.process.stop(SIGINT), 0) << server.process.output();
}
