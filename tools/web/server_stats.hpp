#pragma once
/// \file server_stats.hpp
/// The server's own counters: connections, clients, traffic, and every refusal by reason
/// (hostile HTTP, hostile WebSocket input, bad messages on the bus). Served as JSON on /stats
/// and sent to each page once a second. Touched on the server's one I/O thread only; the bus
/// thread's counters come in as a snapshot.
#include <cstdint>
#include <string>

#include "refusal.hpp"

namespace raymcl::web {

/// Counted on the bus thread (bus_listener) or while indexing a recorded run.
struct BusCounters {
  std::int64_t messages = 0;         ///< Messages handled on the subscribed channels.
  std::int64_t frames_skipped = 0;   ///< Depth frames not decoded (over the depth rate).
  std::int64_t events_dropped = 0;   ///< Bus events the server was too busy to take.
  std::int64_t inits_published = 0;  ///< RAYMCL_INIT messages sent.
  NamedReasonCounter rejected;       ///< Bad messages, by reason ("bad_hash", "wrong_size"...).
};

struct ServerStats {
  std::int64_t connections_total = 0;  ///< TCP connections accepted.
  std::int64_t connections_open = 0;   ///< Open now (HTTP and WebSocket).
  std::int64_t http_requests = 0;      ///< Requests parsed.
  std::int64_t clients_total = 0;      ///< WebSocket clients accepted.
  std::int64_t clients_open = 0;       ///< WebSocket clients now.
  std::int64_t client_messages = 0;    ///< Messages received from clients.
  std::int64_t messages_sent = 0;      ///< Messages written to clients.
  std::int64_t bytes_sent = 0;         ///< Payload bytes written to clients.
  std::int64_t messages_dropped = 0;   ///< Not sent: over a client's rate, or superseded.
  NamedReasonCounter rejected;         ///< Refused connections, requests and client messages.
};

/// Resident memory of this process (kB, from /proc/self/status), 0 when unknown.
std::int64_t resident_memory_kb();

/// The counters as one JSON object (the /stats document).
std::string stats_json(const ServerStats& server, const BusCounters& bus, double uptime_s);

}  // namespace raymcl::web
