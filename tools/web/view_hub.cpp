#include "view_hub.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "init_request.hpp"
#include "json_text.hpp"
#include "text_format.hpp"
#include "wire_pose.hpp"

namespace raymcl::web {

namespace {

using tools::json_number;
using tools::json_string;

constexpr double kTickS = 0.05;                // playback and housekeeping period
constexpr std::size_t kMaxTrajectory = 20000;  // points kept for clients that connect later
constexpr std::size_t kMaxSentTrajectory = 5000;
constexpr std::size_t kMaxSamples = 3000;  // plot samples kept
constexpr std::size_t kMaxSentSamples = 600;

std::int64_t now_utime() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

/// Compares without an early exit, so the time taken does not tell how much of a token matched.
bool same_token(const std::string& a, const std::string& b) {
  unsigned diff = a.size() == b.size() ? 0u : 1u;
  for (std::size_t i = 0; i < a.size(); ++i)
    diff |= static_cast<unsigned>(static_cast<unsigned char>(a[i]) ^
                                  static_cast<unsigned char>(i < b.size() ? b[i] : 0));
  return diff == 0;
}

/// At most max_count elements of `items`, evenly spaced, first and last included.
template <class T, class Container>
std::vector<T> evenly_spaced(const Container& items, std::size_t max_count) {
  std::vector<T> out;
  const std::size_t n = items.size();
  if (n <= max_count) return std::vector<T>(items.begin(), items.end());
  out.reserve(max_count);
  for (std::size_t k = 0; k < max_count; ++k) out.push_back(items[k * (n - 1) / (max_count - 1)]);
  return out;
}

double median_camera_z(const RecordedRun& run, const Pose3d& T_body_cam) {
  std::vector<double> z;
  for (const EstimateSample& e : run.estimates())
    z.push_back(camera_pose(e.T_map_body, T_body_cam).translation().z());
  if (z.empty()) return NAN;
  std::nth_element(z.begin(), z.begin() + static_cast<std::ptrdiff_t>(z.size() / 2), z.end());
  return z[z.size() / 2];
}

}  // namespace

ViewHub::ViewHub(boost::asio::io_context& io, const WebOptions& options, MapScene& scene,
                 const DepthComparison& depth, BusListener* bus, const RecordedRun* run,
                 ServerStats& stats)
    : io_(io),
      options_(options),
      scene_(scene),
      depth_(depth),
      bus_(bus),
      run_(run),
      stats_(stats),
      timer_(io),
      init_bucket_(options.limits.inits_hz, 2.0) {
  double height = options.slice_height;
  if (!std::isfinite(height) && run_ != nullptr)
    height = median_camera_z(*run_, options.config.T_body_cam);
  if (!std::isfinite(height)) height = scene_.default_camera_z();
  scene_.slice_message(height);
}

void ViewHub::start() {
  running_ = true;
  started_s_ = last_tick_s_ = steady_seconds();
  schedule_tick();
}

void ViewHub::stop() {
  running_ = false;
  timer_.cancel();
  std::vector<ClientSession*> sessions;
  for (const Client& c : clients_) sessions.push_back(c.session);
  for (ClientSession* s : sessions) s->disconnect("shutdown");
}

void ViewHub::schedule_tick() {
  if (!running_) return;
  timer_.expires_after(std::chrono::milliseconds(static_cast<int>(kTickS * 1000)));
  timer_.async_wait([this](const boost::system::error_code& ec) {
    if (!ec) tick();
  });
}

void ViewHub::tick() {
  const double now = steady_seconds();
  const double dt = now - last_tick_s_;
  last_tick_s_ = now;
  for (Client& c : clients_)
    if (c.playback) c.playback->advance(dt, now);
  if (now - last_counters_s_ >= 1.0) {
    last_counters_s_ = now;
    std::vector<ClientSession*> slow;
    for (Client& c : clients_) {
      if (c.session->too_slow(now))
        slow.push_back(c.session);
      else
        send_server_counters(c, now);
    }
    for (ClientSession* s : slow) s->disconnect("too_slow");
  }
  schedule_tick();
}

OutboxLimits ViewHub::outbox_limits() const {
  OutboxLimits l;
  const ClientRates& r = options_.rates;
  l.rate_hz[static_cast<std::size_t>(Stream::kEstimate)] = r.estimate_hz;
  l.rate_hz[static_cast<std::size_t>(Stream::kParticles)] = r.particles_hz;
  l.rate_hz[static_cast<std::size_t>(Stream::kDepth)] = r.depth_hz;
  l.rate_hz[static_cast<std::size_t>(Stream::kStatus)] = r.status_hz;
  l.max_bytes = options_.limits.max_backlog_bytes;
  return l;
}

BusCounters ViewHub::bus_counters() const {
  if (bus_ != nullptr) return bus_->counters();
  if (run_ != nullptr) return run_->counters();
  return BusCounters();
}

ViewHub::Client* ViewHub::find(ClientSession& session) {
  for (Client& c : clients_)
    if (c.session == &session) return &c;
  return nullptr;
}

void ViewHub::broadcast(const OutMessagePtr& message) {
  for (Client& c : clients_) c.session->send(message);
}

std::string ViewHub::hello_json() const {
  const auto b = scene_.map().bounds();
  const service::LocalizerConfig& cfg = options_.config;
  const ClientRates& r = options_.rates;
  const auto n3 = [](double x) { return json_number(x, "%.3f"); };
  std::string log = "null";
  if (run_ != nullptr) {
    const auto slash = run_->path().find_last_of('/');
    log = "{\"name\":" +
          json_string(slash == std::string::npos ? run_->path() : run_->path().substr(slash + 1)) +
          ",\"duration\":" + n3(run_->duration_s()) +
          ",\"estimates\":" + std::to_string(run_->estimates().size()) +
          ",\"particles\":" + std::to_string(run_->particles().size()) +
          ",\"statuses\":" + std::to_string(run_->statuses().size()) +
          ",\"frames\":" + std::to_string(run_->frames().size()) + "}";
  }
  return "{\"type\":\"hello\",\"version\":1,\"mode\":" +
         std::string(run_ != nullptr ? "\"log\"" : "\"live\"") +
         ",\"read_only\":" + (options_.read_only ? "true" : "false") +
         ",\"token_required\":" + (options_.token.empty() ? "false" : "true") +
         ",\"map\":{\"name\":" + json_string(scene_.name()) + ",\"x_min\":" + n3(b.min().x()) +
         ",\"x_max\":" + n3(b.max().x()) + ",\"y_min\":" + n3(b.min().y()) +
         ",\"y_max\":" + n3(b.max().y()) + ",\"z_min\":" + n3(b.min().z()) +
         ",\"z_max\":" + n3(b.max().z()) +
         ",\"triangles\":" + std::to_string(scene_.map().triangle_count()) + "}" +
         ",\"camera\":{\"width\":" + std::to_string(cfg.intrinsics.width) +
         ",\"height\":" + std::to_string(cfg.intrinsics.height) +
         ",\"decimated_width\":" + std::to_string(depth_.width()) +
         ",\"decimated_height\":" + std::to_string(depth_.height()) + "}" +
         ",\"depth\":{\"d_min\":" + n3(depth_.d_min()) + ",\"d_max\":" + n3(depth_.d_max()) + "}" +
         ",\"channels\":{\"estimate\":" + json_string(cfg.channels.estimate) +
         ",\"particles\":" + json_string(cfg.channels.particles) +
         ",\"status\":" + json_string(cfg.channels.status) +
         ",\"init\":" + json_string(cfg.channels.init) +
         ",\"kinect_frame\":" + json_string(cfg.channels.kinect_frame) +
         ",\"openni_frame\":" + json_string(cfg.channels.openni_frame) + "}" +
         ",\"rates\":{\"estimate\":" + n3(r.estimate_hz) + ",\"particles\":" + n3(r.particles_hz) +
         ",\"depth\":" + n3(r.depth_hz) + ",\"status\":" + n3(r.status_hz) + "}" +
         ",\"particles_max\":" + std::to_string(r.particles_max) + ",\"log\":" + log + "}";
}

OutMessagePtr ViewHub::history_now() {
  // Viewers that connect together (a page reloaded in many tabs, a reconnect storm) share one
  // encoding of up to ~150 kB rather than each holding its own.
  const double now = steady_seconds();
  if (!history_message_ || now - history_message_s_ > 0.5) {
    history_message_ =
        make_message(Stream::kControl,
                     history_json(evenly_spaced<TrajectoryPoint>(trajectory_, kMaxSentTrajectory),
                                  evenly_spaced<PlotSample>(samples_, kMaxSentSamples)));
    history_message_s_ = now;
  }
  return history_message_;
}

void ViewHub::attach(ClientSession& session) {
  clients_.push_back(Client{&session, nullptr, 0, steady_seconds(), 0.0});
  Client& c = clients_.back();
  session.send(make_message(Stream::kControl, hello_json()));
  session.send(scene_.slice_message(scene_.slice_height()));
  if (auto free = scene_.free_space_message()) session.send(free);
  if (run_ != nullptr) {
    c.playback =
        std::make_unique<LogPlayback>(*run_, &depth_, options_.rates,
                                      [&session](OutMessagePtr m) { session.send(std::move(m)); });
    c.playback->advance(0.0, steady_seconds());
    return;
  }
  session.send(history_now());
  for (const OutMessagePtr& m :
       {latest_estimate_message_, latest_particles_, latest_status_, latest_depth_})
    if (m) session.send(m);
}

void ViewHub::detach(ClientSession& session) {
  clients_.erase(std::remove_if(clients_.begin(), clients_.end(),
                                [&](const Client& c) { return c.session == &session; }),
                 clients_.end());
}

void ViewHub::send_server_counters(Client& c, double now_s) {
  const std::int64_t bytes = c.session->bytes_sent();
  if (now_s > c.last_bytes_s) c.bytes_per_s = (bytes - c.last_bytes) / (now_s - c.last_bytes_s);
  c.last_bytes = bytes;
  c.last_bytes_s = now_s;
  const BusCounters bus = bus_counters();
  c.session->send(make_message(
      Stream::kServer, "{\"type\":\"server\",\"clients\":" + std::to_string(clients_.size()) +
                           ",\"bytes\":" + std::to_string(bytes) +
                           ",\"bytes_per_s\":" + json_number(c.bytes_per_s, "%.0f") +
                           ",\"dropped\":" + std::to_string(c.session->messages_dropped()) +
                           ",\"rejected\":" + std::to_string(stats_.rejected.total()) +
                           ",\"bus_messages\":" + std::to_string(bus.messages) +
                           ",\"bus_rejected\":" + std::to_string(bus.rejected.total()) +
                           ",\"uptime\":" + json_number(now_s - started_s_, "%.0f") + "}"));
}

void ViewHub::on_bus_event(BusEvent&& event) {
  if (auto* e = std::get_if<EstimateSample>(&event)) {
    on_estimate(*e);
  } else if (auto* p = std::get_if<raymcl::particles_t>(&event)) {
    latest_particles_ =
        make_message(Stream::kParticles, particles_binary(*p, options_.rates.particles_max), true);
    broadcast(latest_particles_);
  } else if (auto* s = std::get_if<raymcl::status_t>(&event)) {
    latest_status_ = make_message(Stream::kStatus, status_json(*s));
    broadcast(latest_status_);
  } else if (auto* d = std::get_if<DepthPair>(&event)) {
    latest_depth_ =
        make_message(Stream::kDepth, depth_binary(*d, depth_.d_min(), depth_.d_max()), true);
    broadcast(latest_depth_);
  }
}

void ViewHub::on_estimate(const EstimateSample& e) {
  // A clock that jumps back a second or more is a new run (a log played again): start over.
  if (latest_estimate_ && e.utime < latest_estimate_->utime - 1000000) {
    trajectory_.clear();
    samples_.clear();
    history_message_.reset();
    latest_particles_.reset();
    latest_depth_.reset();
    broadcast(make_message(Stream::kControl, "{\"type\":\"reset\"}"));
  }
  latest_estimate_ = e;
  const TrajectoryPoint p = trajectory_point(e);
  if (trajectory_.empty() ||
      std::hypot(p.x - trajectory_.back().x, p.y - trajectory_.back().y) >= 0.01 ||
      p.t_s - trajectory_.back().t_s >= 1.0)
    trajectory_.push_back(p);
  if (trajectory_.size() > kMaxTrajectory) {
    // Halve the resolution of the past rather than forget it.
    std::size_t kept = 0;
    for (std::size_t i = 0; i < trajectory_.size(); i += 2) trajectory_[kept++] = trajectory_[i];
    trajectory_.resize(kept);
  }
  samples_.push_back(plot_sample(e));
  if (samples_.size() > kMaxSamples) samples_.pop_front();
  latest_estimate_message_ = make_message(Stream::kEstimate, estimate_json(e));
  broadcast(latest_estimate_message_);

  // The slice follows the camera to another floor or a very different height (stairs, a
  // mezzanine), not the bob of a hand-held camera: each new slice is a map message to everyone.
  if (!std::isfinite(options_.slice_height)) {
    const double z = camera_pose(e.T_map_body, options_.config.T_body_cam).translation().z();
    const double now = steady_seconds();
    if (std::abs(z - scene_.slice_height()) > 0.5 && now - last_slice_s_ > 5.0) {
      last_slice_s_ = now;
      broadcast(scene_.slice_message(z));
    }
  }
}

void ViewHub::handle(ClientSession& session, const ClientCommand& command) {
  Client* c = find(session);
  if (c == nullptr) return;
  if (const auto* pose = std::get_if<InitPoseCommand>(&command)) return init_pose(session, *pose);
  if (const auto* global = std::get_if<InitGlobalCommand>(&command))
    return init_global(session, global->token);
  if (const auto* rates = std::get_if<RatesCommand>(&command)) {
    const ClientRates& cap = options_.rates;
    if (rates->estimate_hz)
      session.set_rate(Stream::kEstimate, std::min(*rates->estimate_hz, cap.estimate_hz));
    if (rates->particles_hz)
      session.set_rate(Stream::kParticles, std::min(*rates->particles_hz, cap.particles_hz));
    if (rates->depth_hz) session.set_rate(Stream::kDepth, std::min(*rates->depth_hz, cap.depth_hz));
    return;
  }
  if (!c->playback) {
    stats_.rejected.add("not_a_recording");
    session.send(
        make_message(Stream::kControl, reply_json("error", false, "playback commands need --log")));
    return;
  }
  if (const auto* play = std::get_if<PlayCommand>(&command))
    c->playback->set_playing(play->playing);
  if (const auto* seek = std::get_if<SeekCommand>(&command)) c->playback->seek(seek->t_s);
  if (const auto* speed = std::get_if<SpeedCommand>(&command)) c->playback->set_speed(speed->speed);
}

bool ViewHub::may_publish(ClientSession& session, const std::string& token,
                          const char* reply_type) {
  const auto refuse = [&](const char* reason, const std::string& why) {
    stats_.rejected.add(reason);
    session.send(make_message(Stream::kControl, reply_json(reply_type, false, why)));
    return false;
  };
  if (bus_ == nullptr) return refuse("read_only", "a recorded run: nothing to initialise");
  if (options_.read_only) return refuse("read_only", "the server is read-only (--read-only)");
  if (!options_.token.empty() && !same_token(token, options_.token))
    return refuse("bad_token", "wrong or missing token (open the page with ?token=...)");
  if (!init_bucket_.take(steady_seconds()))
    return refuse("init_rate", "too many initialisation requests; try again in a second");
  return true;
}

void ViewHub::init_pose(ClientSession& session, const InitPoseCommand& c) {
  if (!may_publish(session, c.token, "init_pose")) return;
  // The camera stays at the height it has (the newest estimate's), else at the configured
  // global-init height above the floor under the point.
  const Pose3d& T_body_cam = options_.config.T_body_cam;
  const double camera_z =
      latest_estimate_ ? camera_pose(latest_estimate_->T_map_body, T_body_cam).translation().z()
                       : scene_.default_camera_z(c.x, c.y);
  const double yaw = std::remainder(c.yaw, 2.0 * M_PI);
  const Pose3d T_map_body = level_body_pose(c.x, c.y, camera_z - T_body_cam.translation().z(), yaw);
  const bool ok = bus_->publish_init(pose_init_request(T_map_body, T_body_cam, now_utime()));
  if (!ok) stats_.rejected.add("publish_failed");
  session.send(make_message(
      Stream::kControl,
      reply_json(
          "init_pose", ok,
          ok ? tools::format("%s: pose x %.2f m, y %.2f m, heading %.1f deg published",
                             options_.config.channels.init.c_str(), c.x, c.y, yaw * 180.0 / M_PI)
             : std::string("LCM publish failed"))));
}

void ViewHub::init_global(ClientSession& session, const std::string& token) {
  if (!may_publish(session, token, "init_global")) return;
  const bool ok = bus_->publish_init(global_init_request(now_utime()));
  if (!ok) stats_.rejected.add("publish_failed");
  session.send(make_message(
      Stream::kControl,
      reply_json("init_global", ok,
                 ok ? options_.config.channels.init + ": global initialisation published"
                    : std::string("LCM publish failed"))));
}

}  // namespace raymcl::web
