#pragma once
/// \file web_test_support.hpp
/// What the raymcl-web tests share: a private network namespace for the whole test process
/// (LCM multicast and the HTTP port stay inside it), child processes stopped by their pid, raw
/// HTTP exchanges, a Beast WebSocket client, and a simulated run of the office map as logs.
#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "json_reader.hpp"
#include "raymcl/estimate_t.hpp"
#include "raymcl/init_t.hpp"
#include "raymcl/status_t.hpp"
#include "test_support.hpp"

namespace raymcl::test {

/// The test process moves into a fresh network namespace with loopback up and multicast routed
/// over it (as the daemon tests' shells do); children inherit it. False when not permitted.
bool enter_private_network();

/// Skips the test when the namespace cannot be made, except under CI=true, where it fails:
/// a test of the real thing must not pass by doing nothing.
#define RAYMCL_REQUIRE_PRIVATE_NETWORK()                                                         \
  do {                                                                                           \
    if (!::raymcl::test::enter_private_network()) {                                              \
      if (::raymcl::test::running_in_ci()) FAIL() << "CI=true: cannot make a network namespace"; \
      GTEST_SKIP() << "cannot make a network namespace here (needs root or user namespaces)";    \
    }                                                                                            \
  } while (0)

/// A fresh directory named after the running test, removed at the end unless the test failed
/// (then its logs and screenshots stay for a look).
class TestDir {
 public:
  explicit TestDir(const std::string& prefix);
  ~TestDir();
  const std::string& path() const { return path_; }
  std::string operator/(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

/// The LCM URL the tests use inside their namespace (any group works there).
inline const char* kTestLcmUrl = "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=8388608";

/// A program started with posix_spawn, its stdout and stderr in a file; stopped (SIGINT, then
/// SIGKILL after a grace period) and reaped by the destructor.
class ChildProcess {
 public:
  ChildProcess(const std::vector<std::string>& argv, const std::string& output_path);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  bool running();
  /// Sends `signal`, waits up to timeout_s; returns the exit code (128 + signal if killed).
  int stop(int signal, double timeout_s = 10.0);
  /// Waits for the process to end by itself; the exit code, or -1 after timeout_s.
  int wait(double timeout_s);
  /// What it printed so far.
  std::string output() const;

 private:
  pid_t pid_ = -1;
  int status_ = -1;
  bool reaped_ = false;
  std::string output_path_;
};

/// Polls `condition` every 50 ms until it holds or timeout_s passes.
template <class F>
bool wait_until(F condition, double timeout_s);

/// Writes `request` to 127.0.0.1:port and returns everything read back until the server closes
/// or timeout_s passes (nothing when it cannot connect).
std::optional<std::string> raw_exchange(int port, const std::string& request,
                                        double timeout_s = 5.0);

/// GET `path` from 127.0.0.1:port; the status code and body (status -1 when no response).
struct HttpReply {
  int status = -1;
  std::string headers;
  std::string body;
};
HttpReply http_get(int port, const std::string& path, const std::string& method = "GET");
/// Parses a raw response.
HttpReply parse_http_reply(const std::string& raw);

/// Waits until GET /stats answers (the server is up); false after timeout_s.
bool wait_for_http(int port, double timeout_s = 30.0);
/// GET /stats, parsed.
std::optional<tools::JsonValue> server_stats(int port);
/// A number at a dotted path of a JSON object ("rejected.flood"); 0 when absent.
double json_at(const tools::JsonValue& v, const std::string& dotted_path);

/// A WebSocket client on Beast (async operations run for a bounded time, so a silent server
/// cannot hang a test).
class WebSocketClient {
 public:
  struct Message {
    bool text = true;
    std::string data;
  };
  /// Connects and upgrades; throws std::runtime_error with Beast's message when refused.
  WebSocketClient(const std::string& host, int port, const std::string& target,
                  const std::string& origin = "", std::size_t max_message_bytes = 64u << 20);
  ~WebSocketClient();
  WebSocketClient(const WebSocketClient&) = delete;
  WebSocketClient& operator=(const WebSocketClient&) = delete;

  /// False when the write failed (connection gone).
  bool send(const std::string& data, bool text = true);
  /// The next message, or nothing after timeout_s or when the connection is gone.
  std::optional<Message> read(double timeout_s);
  /// The next text message whose JSON "type" is `type` (others are skipped).
  std::optional<tools::JsonValue> read_type(const std::string& type, double timeout_s);
  bool open() const;
  /// Raw bytes on the TCP connection under the WebSocket (hostile-frame tests).
  void send_raw(const std::string& bytes);

 private:
  struct Impl;
  Impl* impl_;
};

/// What the test itself hears on the bus (RAYMCL_INIT, RAYMCL_STATUS, RAYMCL_ESTIMATE), on a
/// thread of its own. liblcm's C API: lcm-cpp's member-function subscriptions trip UBSan in
/// liblcm 1.3.1 (see service/daemon/daemon.cpp).
class BusRecorder {
 public:
  explicit BusRecorder(const std::string& url = kTestLcmUrl);
  ~BusRecorder();
  BusRecorder(const BusRecorder&) = delete;
  BusRecorder& operator=(const BusRecorder&) = delete;
  std::vector<raymcl::init_t> inits();
  std::vector<raymcl::status_t> statuses();
  std::vector<raymcl::estimate_t> estimates();
  void clear();

 private:
  struct Impl;
  Impl* impl_;
};

/// A simulated tour of the bundled office map: sim.lcm (depth + VO at 10 Hz, 320x240 frames),
/// gt.txt (true camera poses), out.lcm (raymcl-replay --out-log of it) and merged.lcm (both, in
/// time order: frames and the localizer's outputs, as a live bus carries them).
struct SimulatedRun {
  std::string dir;
  int frames = 0;
};
SimulatedRun simulate_office_run(const std::string& dir, int frames, int seed = 3);

/// raymcl-web's flags for the office map at the test intrinsics.
std::vector<std::string> web_command(int port, const std::vector<std::string>& extra);

/// Decodes base64 (CDP screenshots).
std::string base64_decode(const std::string& text);

template <class F>
bool wait_until(F condition, double timeout_s) {
  for (double waited = 0.0; waited < timeout_s; waited += 0.05) {
    if (condition()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return condition();
}

}  // namespace raymcl::test
