#include "server_stats.hpp"

#include <fstream>

#include "json_text.hpp"

namespace raymcl::web {

namespace {
std::string reasons_json(const NamedReasonCounter& counter) {
  std::string out = "{";
  bool first = true;
  for (const auto& [reason, count] : counter.counts()) {
    if (!first) out += ',';
    first = false;
    out += tools::json_string(reason) + ":" + std::to_string(count);
  }
  return out + "}";
}
}  // namespace

std::int64_t resident_memory_kb() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == "VmRSS:") {
      std::int64_t kb = 0;
      status >> kb;
      return kb;
    }
    status.ignore(1 << 12, '\n');
  }
  return 0;
}

std::string stats_json(const ServerStats& s, const BusCounters& bus, double uptime_s) {
  return "{\"uptime_s\":" + tools::json_number(uptime_s, "%.1f") +
         ",\"rss_kb\":" + std::to_string(resident_memory_kb()) +
         ",\"connections_total\":" + std::to_string(s.connections_total) +
         ",\"connections_open\":" + std::to_string(s.connections_open) +
         ",\"http_requests\":" + std::to_string(s.http_requests) +
         ",\"clients_total\":" + std::to_string(s.clients_total) +
         ",\"clients_open\":" + std::to_string(s.clients_open) +
         ",\"client_messages\":" + std::to_string(s.client_messages) +
         ",\"messages_sent\":" + std::to_string(s.messages_sent) +
         ",\"bytes_sent\":" + std::to_string(s.bytes_sent) +
         ",\"messages_dropped\":" + std::to_string(s.messages_dropped) +
         ",\"rejected\":" + reasons_json(s.rejected) +
         ",\"bus\":{\"messages\":" + std::to_string(bus.messages) +
         ",\"frames_skipped\":" + std::to_string(bus.frames_skipped) +
         ",\"events_dropped\":" + std::to_string(bus.events_dropped) +
         ",\"inits_published\":" + std::to_string(bus.inits_published) +
         ",\"rejected\":" + reasons_json(bus.rejected) + "}}";
}

}  // namespace raymcl::web
