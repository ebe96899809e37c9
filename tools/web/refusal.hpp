#pragma once
/// \file refusal.hpp
/// The web server's own refusals (connections, requests, client messages) and its counters by
/// reason name. Its reasons are open-ended ("flood", "bad_handshake", ...), unlike the service's
/// closed table of bus reasons (raymcl/service/reason.hpp), which it counts by their wire names.
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <string_view>

#include "raymcl/service/reason.hpp"

namespace raymcl::web {

/// Why the server refused a request or a client message: a short machine-stable reason and a
/// one-line message for the client.
struct Refusal {
  std::string reason;
  std::string message;
};

/// Counts by reason name. Not thread-safe.
class NamedReasonCounter {
 public:
  void add(std::string_view reason, std::int64_t n = 1) {
    if (n <= 0 || reason.empty()) return;
    auto it = counts_.find(reason);
    if (it == counts_.end()) it = counts_.emplace(std::string(reason), 0).first;
    it->second += n;
    total_ += n;
  }
  /// A bus reason, under its wire name (kNone is not counted).
  void add(service::Reason reason, std::int64_t n = 1) {
    if (reason != service::Reason::kNone) add(service::name(reason), n);
  }
  void add(const char* reason, std::int64_t n = 1) { add(std::string_view(reason), n); }
  void add(const std::string& reason, std::int64_t n = 1) { add(std::string_view(reason), n); }
  std::int64_t total() const { return total_; }
  bool empty() const { return total_ == 0; }
  /// By name, in name order.
  const std::map<std::string, std::int64_t, std::less<>>& counts() const { return counts_; }

 private:
  std::map<std::string, std::int64_t, std::less<>> counts_;
  std::int64_t total_ = 0;
};

}  // namespace raymcl::web
