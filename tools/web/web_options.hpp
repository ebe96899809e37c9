#pragma once
/// \file web_options.hpp
/// Everything raymcl-web is told on its command line, parsed and range-checked.
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>

#include "raymcl/service/localizer_config.hpp"
#include "usage_error.hpp"

namespace raymcl::web {

using tools::UsageError;

/// What each browser gets at most, per second: the slow-link caps. A client may ask for less.
struct ClientRates {
  double estimate_hz = 30.0;  ///< --estimate-rate: estimates (pose, covariance, plot samples).
  double particles_hz = 2.0;  ///< --particles-rate: particle clouds.
  int particles_max = 1000;   ///< --particles-max: particles per cloud (an even subsample).
  double depth_hz = 2.0;      ///< --depth-rate: measured vs simulated depth pairs.
  double status_hz = 2.0;     ///< --status-rate: RAYMCL_STATUS counters.
};

/// Bounds on what clients can make the server hold or do (hostile input; tools/web/README.md).
struct ServerLimits {
  int max_connections = 64;  ///< --max-connections: open TCP connections; more are closed.
  int max_clients = 16;      ///< --max-clients: WebSocket clients; more get 503.
  std::size_t max_header_bytes = 8192;          ///< An HTTP request header; more is 431.
  std::size_t max_client_message_bytes = 4096;  ///< A WebSocket message from a client.
  double client_messages_hz = 20.0;  ///< Messages a client may send per second (burst of 2 s);
                                     ///< beyond, they are dropped and counted as "flood".
  int flood_close_after = 200;       ///< Flood drops after which the client is disconnected.
  std::size_t max_backlog_bytes = 8u << 20;  ///< Bytes queued for one client before it is
                                             ///< disconnected as too slow.
  double request_timeout_s = 10.0;  ///< --request-timeout: an HTTP request must arrive within.
  double write_timeout_s = 30.0;    ///< A message write to a client must finish within.
  double inits_hz = 2.0;            ///< RAYMCL_INIT publications per second, all clients.
};

struct WebOptions {
  service::LocalizerConfig config;  ///< --config, --map, --intrinsics, --lcm-url: map, camera
                                    ///< intrinsics, T_body_cam, likelihood image, channels.
  std::string bind_address = "127.0.0.1";  ///< --bind.
  int port = 8080;                         ///< --port (0 = any free port, printed at start).
  bool allow_remote = false;               ///< --allow-remote: permits a non-loopback --bind.
  std::string log_path;                    ///< --log: serve this recorded run instead of the bus.
  bool read_only = false;                  ///< --read-only: the page cannot publish RAYMCL_INIT.
  std::string token;          ///< --token: RAYMCL_INIT from the page needs it ("" = none).
  double slice_height = NAN;  ///< --height: map slice z (m); NaN = follow the camera.
  bool free_space = true;     ///< false with --no-free-space: no free-space shading.
  ClientRates rates;          ///< Per-client caps.
  ServerLimits limits;        ///< Hostile-input bounds.
  bool quiet = false;         ///< --quiet: no start-up line.
};

/// Parses argv. Returns nothing when --help was printed (to `help_out`); throws UsageError for a
/// bad command line and std::runtime_error for an unreadable --config.
std::optional<WebOptions> parse_web_options(int argc, const char* const* argv,
                                            std::string& help_out);

/// True for an address only this machine can reach (127.0.0.0/8, ::1).
bool is_loopback_address(const std::string& address);

}  // namespace raymcl::web
