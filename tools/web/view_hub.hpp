#pragma once
/// \file view_hub.hpp
/// The server's state and its clients, on the server's one I/O thread: what the bus (or a
/// recorded run) produced, encoded once and fanned out to every browser through its own outbox;
/// the trajectory and plot so far for clients that connect later; the page's requests (set a
/// pose, global initialisation, playback), checked against --read-only, --token and a rate.
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bus_listener.hpp"
#include "client_command.hpp"
#include "depth_comparison.hpp"
#include "log_playback.hpp"
#include "map_scene.hpp"
#include "net.hpp"
#include "outbox.hpp"
#include "recorded_run.hpp"
#include "server_stats.hpp"
#include "view_messages.hpp"
#include "web_options.hpp"

namespace raymcl::web {

/// One browser as the hub sees it (a WebSocket session implements it).
class ClientSession {
 public:
  virtual ~ClientSession() = default;
  /// Queues a message (the client's outbox applies its caps) and starts writing it.
  virtual void send(OutMessagePtr message) = 0;
  /// Caps one stream's rate for this client.
  virtual void set_rate(Stream stream, double rate_hz) = 0;
  /// Closes the connection, counting `reason` among the server's refusals.
  virtual void disconnect(const std::string& reason) = 0;
  /// Payload bytes written to this client so far.
  virtual std::int64_t bytes_sent() const = 0;
  /// Messages not sent to this client (rate caps, superseded states).
  virtual std::int64_t messages_dropped() const = 0;
  /// True when the client does not keep up (backlog over its cap, or a write stalled).
  virtual bool too_slow(double now_s) const = 0;
};

class ViewHub {
 public:
  /// `bus` is null for a recorded run, `run` null for the live bus; all must outlive the hub.
  ViewHub(boost::asio::io_context& io, const WebOptions& options, MapScene& scene,
          const DepthComparison& depth, BusListener* bus, const RecordedRun* run,
          ServerStats& stats);

  /// Starts the periodic work (playback, per-client counters, slow-client checks).
  void start();
  /// Cancels it and disconnects every client.
  void stop();

  /// A client's WebSocket is open: sends it the hello, the map and everything so far.
  void attach(ClientSession& client);
  void detach(ClientSession& client);
  void handle(ClientSession& client, const ClientCommand& command);
  void on_bus_event(BusEvent&& event);

  /// The caps every new client's outbox starts with.
  OutboxLimits outbox_limits() const;
  std::size_t client_count() const { return clients_.size(); }
  /// Counters of the bus (live) or of reading the recorded run.
  BusCounters bus_counters() const;

 private:
  struct Client {
    ClientSession* session = nullptr;
    std::unique_ptr<LogPlayback> playback;  ///< Recorded run only.
    std::int64_t last_bytes = 0;
    double last_bytes_s = 0.0;
    double bytes_per_s = 0.0;
  };

  Client* find(ClientSession& session);
  void broadcast(const OutMessagePtr& message);
  void tick();
  void schedule_tick();
  void send_server_counters(Client& client, double now_s);
  std::string hello_json() const;
  /// The trajectory and plot so far, as one shared message.
  OutMessagePtr history_now();

  void on_estimate(const EstimateSample& e);
  void init_pose(ClientSession& client, const InitPoseCommand& c);
  void init_global(ClientSession& client, const std::string& token);
  /// Read-only, token and rate checks of a RAYMCL_INIT request; false after replying.
  bool may_publish(ClientSession& client, const std::string& token, const char* reply_type);

  boost::asio::io_context& io_;
  const WebOptions& options_;
  MapScene& scene_;
  const DepthComparison& depth_;
  BusListener* bus_;
  const RecordedRun* run_;
  ServerStats& stats_;
  boost::asio::steady_timer timer_;
  bool running_ = false;
  double last_tick_s_ = 0.0;
  double last_counters_s_ = 0.0;
  double started_s_ = 0.0;

  std::vector<Client> clients_;
  TokenBucket init_bucket_;

  // Live state, for clients that connect later.
  std::vector<TrajectoryPoint> trajectory_;
  std::deque<PlotSample> samples_;
  std::optional<EstimateSample> latest_estimate_;
  OutMessagePtr latest_estimate_message_, latest_particles_, latest_status_, latest_depth_;
  double last_slice_s_ = -1e9;
  OutMessagePtr history_message_;
  double history_message_s_ = -1e9;
};

}  // namespace raymcl::web
