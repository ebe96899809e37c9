#include "web_test_support.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#ifdef NO_DATA
#undef NO_DATA  // <netdb.h>'s macro, against fovis::update_t::NO_DATA (tools/web/net.hpp)
#endif

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <lcm/lcm-cpp.hpp>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "program_runner.hpp"
#include "test_support.hpp"

extern char** environ;

namespace raymcl::test {

namespace beast = boost::beast;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;

TestDir::TestDir(const std::string& prefix) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  path_ = temp_dir(prefix + "_" + (info ? std::string(info->name()) : "main"));
}

TestDir::~TestDir() {
  if (!::testing::Test::HasFailure()) {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
}

namespace {
bool write_proc(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  return static_cast<bool>(out.flush());
}
}  // namespace

bool enter_private_network() {
  if (unshare(CLONE_NEWNET) != 0) {
    // Not root: a user namespace first, in which this process is root.
    const uid_t uid = getuid();
    const gid_t gid = getgid();
    if (unshare(CLONE_NEWUSER | CLONE_NEWNET) != 0) return false;
    write_proc("/proc/self/setgroups", "deny");
    if (!write_proc("/proc/self/uid_map", "0 " + std::to_string(uid) + " 1") ||
        !write_proc("/proc/self/gid_map", "0 " + std::to_string(gid) + " 1"))
      return false;
  }
  if (std::system("ip link set lo up && ip route add 224.0.0.0/4 dev lo") != 0) return false;
  // Bigger socket buffers for depth frames, where allowed (as the daemon tests do).
  std::system("sysctl -q -w net.core.rmem_max=16777216 >/dev/null 2>&1");
  return true;
}

ChildProcess::ChildProcess(const std::vector<std::string>& argv, const std::string& output_path)
    : output_path_(output_path) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, output_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  // Its own process group, so that stop() reaches what it starts (Chromium's helpers) too.
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const int rc = posix_spawnp(&pid_, args[0], &actions, &attr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) {
    pid_ = -1;
    throw std::runtime_error("cannot start " + argv[0] + ": " + std::strerror(rc));
  }
}

ChildProcess::~ChildProcess() {
  if (pid_ > 0 && !reaped_) stop(SIGINT, 5.0);
}

bool ChildProcess::running() {
  if (reaped_ || pid_ <= 0) return false;
  int status = 0;
  const pid_t r = waitpid(pid_, &status, WNOHANG);
  if (r == pid_) {
    reaped_ = true;
    status_ = status;
    kill(-pid_, SIGKILL);  // what it left behind in its group
    return false;
  }
  return true;
}

int ChildProcess::wait(double timeout_s) {
  if (!wait_until([&] { return !running(); }, timeout_s)) return -1;
  if (WIFEXITED(status_)) return WEXITSTATUS(status_);
  return 128 + WTERMSIG(status_);
}

int ChildProcess::stop(int signal, double timeout_s) {
  if (pid_ <= 0) return -1;
  if (!reaped_) {
    kill(-pid_, signal);
    if (wait(timeout_s) < 0) {
      kill(-pid_, SIGKILL);
      wait(5.0);
    }
  }
  if (!reaped_) return -1;
  if (WIFEXITED(status_)) return WEXITSTATUS(status_);
  return 128 + WTERMSIG(status_);
}

std::string ChildProcess::output() const { return read_file(output_path_); }

std::optional<std::string> raw_exchange(int port, const std::string& request, double timeout_s) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return std::nullopt;
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    close(fd);
    return std::nullopt;
  }
  std::size_t sent = 0;
  while (sent < request.size()) {
    const ssize_t n = ::send(fd, request.data() + sent, request.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) break;  // the server may close early (a refused request); read what it said
    sent += static_cast<std::size_t>(n);
  }
  std::string reply;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    pollfd p{fd, POLLIN, 0};
    const int left_ms = static_cast<int>(std::chrono::duration_cast<std::chrono::milliseconds>(
                                             deadline - std::chrono::steady_clock::now())
                                             .count());
    if (poll(&p, 1, std::max(1, left_ms)) <= 0) break;
    char buf[8192];
    const ssize_t n = recv(fd, buf, sizeof buf, 0);
    if (n <= 0) break;
    reply.append(buf, static_cast<std::size_t>(n));
  }
  close(fd);
  return reply;
}

HttpReply parse_http_reply(const std::string& raw) {
  HttpReply r;
  if (raw.rfind("HTTP/1.", 0) != 0 || raw.size() < 12) return r;
  r.status = std::atoi(raw.substr(9, 3).c_str());
  const auto end = raw.find("\r\n\r\n");
  r.headers = raw.substr(0, end);
  if (end != std::string::npos) r.body = raw.substr(end + 4);
  return r;
}

HttpReply http_get(int port, const std::string& path, const std::string& method) {
  const auto raw = raw_exchange(port, method + " " + path + " HTTP/1.1\r\nHost: 127.0.0.1:" +
                                          std::to_string(port) + "\r\nConnection: close\r\n\r\n");
  return raw ? parse_http_reply(*raw) : HttpReply{};
}

bool wait_for_http(int port, double timeout_s) {
  return wait_until([&] { return http_get(port, "/stats").status == 200; }, timeout_s);
}

std::optional<tools::JsonValue> server_stats(int port) {
  const HttpReply r = http_get(port, "/stats");
  if (r.status != 200) return std::nullopt;
  std::string error;
  return tools::parse_json(r.body, error);
}

double json_at(const tools::JsonValue& v, const std::string& dotted_path) {
  const tools::JsonValue* at = &v;
  std::stringstream path(dotted_path);
  std::string key;
  while (std::getline(path, key, '.')) {
    at = at->find(key);
    if (at == nullptr) return 0.0;
  }
  return at->is_number() ? at->as_number() : 0.0;
}

struct WebSocketClient::Impl {
  net::io_context io;
  websocket::stream<beast::tcp_stream> ws{io};
  beast::flat_buffer buffer;
  bool is_open = false;
  // One read stays pending across read() calls that time out: cancelling it would leave the
  // stream unusable. Its completion lands here, never on a caller's stack.
  bool read_pending = false, read_done = false;
  beast::error_code read_ec;
  bool write_done = false;
  beast::error_code write_ec;

  /// Runs handlers until `done()` or timeout_s; false on timeout.
  template <class Done>
  bool run_until(Done done, double timeout_s) {
    const auto deadline = std::chrono::steady_clock::now() +
                          std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                              std::chrono::duration<double>(timeout_s));
    while (!done()) {
      if (std::chrono::steady_clock::now() >= deadline) return false;
      io.restart();
      io.run_one_until(deadline);
    }
    return true;
  }
};

WebSocketClient::WebSocketClient(const std::string& host, int port, const std::string& target,
                                 const std::string& origin, std::size_t max_message_bytes)
    : impl_(new Impl) {
  beast::error_code ec;
  tcp::endpoint endpoint(net::ip::make_address(host), static_cast<unsigned short>(port));
  beast::get_lowest_layer(impl_->ws).socket().connect(endpoint, ec);
  if (ec) {
    delete impl_;
    throw std::runtime_error("connect: " + ec.message());
  }
  impl_->ws.read_message_max(max_message_bytes);
  impl_->ws.set_option(websocket::stream_base::decorator([origin](websocket::request_type& req) {
    if (!origin.empty()) req.set(beast::http::field::origin, origin);
  }));
  Impl* impl = impl_;
  impl->ws.async_handshake(host + ":" + std::to_string(port), target, [impl](beast::error_code e) {
    impl->write_ec = e;
    impl->write_done = true;
  });
  if (!impl->run_until([impl] { return impl->write_done; }, 10.0) || impl->write_ec) {
    const std::string why = impl->write_done ? impl->write_ec.message() : "handshake timeout";
    beast::error_code ignored;
    beast::get_lowest_layer(impl->ws).socket().close(ignored);
    impl->run_until([impl] { return impl->write_done; }, 2.0);
    delete impl_;
    throw std::runtime_error("WebSocket handshake: " + why);
  }
  impl_->is_open = true;
}

WebSocketClient::~WebSocketClient() {
  beast::error_code ec;
  beast::get_lowest_layer(impl_->ws).socket().close(ec);
  Impl* impl = impl_;
  impl->run_until([impl] { return !impl->read_pending || impl->read_done; }, 2.0);
  delete impl_;
}

bool WebSocketClient::open() const { return impl_->is_open; }

bool WebSocketClient::send(const std::string& data, bool text) {
  if (!impl_->is_open) return false;
  Impl* impl = impl_;
  impl->ws.text(text);
  impl->write_done = false;
  auto payload = std::make_shared<std::string>(data);
  impl->ws.async_write(net::buffer(*payload), [impl, payload](beast::error_code e, std::size_t) {
    impl->write_ec = e;
    impl->write_done = true;
  });
  if (!impl->run_until([impl] { return impl->write_done; }, 10.0) || impl->write_ec)
    impl->is_open = false;
  return impl->is_open;
}

void WebSocketClient::send_raw(const std::string& bytes) {
  beast::error_code ec;
  net::write(beast::get_lowest_layer(impl_->ws).socket(), net::buffer(bytes), ec);
}

std::optional<WebSocketClient::Message> WebSocketClient::read(double timeout_s) {
  Impl* impl = impl_;
  if (!impl->is_open) return std::nullopt;
  if (!impl->read_pending) {
    impl->read_pending = true;
    impl->read_done = false;
    impl->ws.async_read(impl->buffer, [impl](beast::error_code e, std::size_t) {
      impl->read_ec = e;
      impl->read_done = true;
    });
  }
  if (!impl->run_until([impl] { return impl->read_done; }, timeout_s)) return std::nullopt;
  impl->read_pending = false;
  if (impl->read_ec) {
    impl->is_open = false;
    return std::nullopt;
  }
  Message m{impl->ws.got_text(), beast::buffers_to_string(impl->buffer.data())};
  impl->buffer.consume(impl->buffer.size());
  return m;
}

std::optional<tools::JsonValue> WebSocketClient::read_type(const std::string& type,
                                                           double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    const double left =
        std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
    const auto m = read(std::max(0.01, left));
    if (!m) return std::nullopt;
    if (!m->text) continue;
    std::string error;
    auto json = tools::parse_json(m->data, error);
    if (!json || !json->is_object()) continue;
    const tools::JsonValue* t = json->find("type");
    if (t != nullptr && t->is_string() && t->as_string() == type) return json;
  }
  return std::nullopt;
}

struct BusRecorder::Impl {
  lcm::LCM lcm;
  std::mutex mutex;
  std::vector<raymcl::init_t> inits;
  std::vector<raymcl::status_t> statuses;
  std::vector<raymcl::estimate_t> estimates;
  std::atomic<bool> stop{false};
  std::thread thread;

  explicit Impl(const std::string& url) : lcm(url) {}

  template <class T>
  static void on(const lcm_recv_buf_t* rbuf, const char*, void* user) {
    auto* out = static_cast<std::pair<Impl*, std::vector<T>*>*>(user);
    T msg;
    if (msg.decode(rbuf->data, 0, static_cast<int>(rbuf->data_size)) < 0) return;
    std::lock_guard<std::mutex> lock(out->first->mutex);
    out->second->push_back(msg);
  }
  std::pair<Impl*, std::vector<raymcl::init_t>*> init_sink{this, &inits};
  std::pair<Impl*, std::vector<raymcl::status_t>*> status_sink{this, &statuses};
  std::pair<Impl*, std::vector<raymcl::estimate_t>*> estimate_sink{this, &estimates};
};

BusRecorder::BusRecorder(const std::string& url) : impl_(new Impl(url)) {
  lcm_t* c = impl_->lcm.getUnderlyingLCM();
  lcm_subscribe(c, "RAYMCL_INIT", &Impl::on<raymcl::init_t>, &impl_->init_sink);
  lcm_subscribe(c, "RAYMCL_STATUS", &Impl::on<raymcl::status_t>, &impl_->status_sink);
  lcm_subscribe(c, "RAYMCL_ESTIMATE", &Impl::on<raymcl::estimate_t>, &impl_->estimate_sink);
  impl_->thread = std::thread([impl = impl_] {
    while (!impl->stop) impl->lcm.handleTimeout(50);
  });
}

BusRecorder::~BusRecorder() {
  impl_->stop = true;
  impl_->thread.join();
  delete impl_;
}

std::vector<raymcl::init_t> BusRecorder::inits() {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->inits;
}

std::vector<raymcl::status_t> BusRecorder::statuses() {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->statuses;
}

std::vector<raymcl::estimate_t> BusRecorder::estimates() {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->estimates;
}

void BusRecorder::clear() {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->inits.clear();
  impl_->statuses.clear();
  impl_->estimates.clear();
}

namespace {
struct Event {
  std::int64_t timestamp;
  std::string channel;
  std::vector<std::uint8_t> data;
};

std::vector<Event> read_events(const std::string& path) {
  std::vector<Event> events;
  lcm::LogFile log(path, "r");
  while (const lcm::LogEvent* e = log.readNextEvent()) {
    const auto* p = static_cast<const std::uint8_t*>(e->data);
    events.push_back({e->timestamp, e->channel, std::vector<std::uint8_t>(p, p + e->datalen)});
  }
  return events;
}
}  // namespace

SimulatedRun simulate_office_run(const std::string& dir, int frames, int seed) {
  const std::string intrinsics = "320,240,262.5,262.5,159.5,119.5";
  const CommandResult sim =
      run_command(program_path("raymcl-sim") + " --map " + source_path("maps/office/office.ply") +
                  " --path tour --frames " + std::to_string(frames) + " --rate 10 --seed " +
                  std::to_string(seed) + " --intrinsics " + intrinsics +
                  " --no-rgb --quiet --out-log " + dir + "/sim.lcm --gt-tum " + dir + "/gt.txt");
  if (sim.exit_code != 0) throw std::runtime_error("raymcl-sim failed: " + sim.output);
  const CommandResult replay = run_command(
      program_path("raymcl-replay") + " --config " + source_path("maps/office/raymcl.yaml") +
      " --intrinsics " + intrinsics + " --log " + dir + "/sim.lcm --init-tum " + dir +
      "/gt.txt --particles 500 --quiet --out-log " + dir + "/out.lcm");
  if (replay.exit_code != 0) throw std::runtime_error("raymcl-replay failed: " + replay.output);
  // The bus of a live run: each frame, then what the localizer made of it (replay stamps its
  // outputs with the frame's time, so a stable sort keeps that order).
  std::vector<Event> events = read_events(dir + "/sim.lcm");
  for (Event& e : read_events(dir + "/out.lcm")) events.push_back(std::move(e));
  std::stable_sort(events.begin(), events.end(),
                   [](const Event& a, const Event& b) { return a.timestamp < b.timestamp; });
  lcm::LogFile merged(dir + "/merged.lcm", "w");
  std::int64_t n = 0;
  for (Event& e : events) {
    lcm::LogEvent event;
    event.eventnum = n++;
    event.timestamp = e.timestamp;
    event.channel = e.channel;
    event.datalen = static_cast<std::int32_t>(e.data.size());
    event.data = e.data.data();
    merged.writeEvent(&event);
  }
  return {dir, frames};
}

std::vector<std::string> web_command(int port, const std::vector<std::string>& extra) {
  std::vector<std::string> argv = {program_path("raymcl-web"),
                                   "--config",
                                   source_path("maps/office/raymcl.yaml"),
                                   "--intrinsics",
                                   "320,240,262.5,262.5,159.5,119.5",
                                   "--port",
                                   std::to_string(port),
                                   "--quiet"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return argv;
}

std::string base64_decode(const std::string& text) {
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
  };
  std::string out;
  unsigned bits = 0;
  int count = 0;
  for (const char c : text) {
    const int v = value(c);
    if (v < 0) continue;  // '=' padding, line breaks
    bits = (bits << 6) | static_cast<unsigned>(v);
    count += 6;
    if (count >= 8) {
      count -= 8;
      out += static_cast<char>((bits >> count) & 0xFF);
    }
  }
  return out;
}

}  // namespace raymcl::test
