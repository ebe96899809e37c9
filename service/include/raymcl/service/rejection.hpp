#pragma once
/// \file rejection.hpp
/// Why an input from the bus was refused (SPEC §5: "a bad message is counted, reported on
/// RAYMCL_STATUS, and skipped").
#include <string>

namespace raymcl::service {

/// A refusal: a short, machine-stable `reason` that status counters aggregate (e.g. "bad_size",
/// "zlib", "truncated") and a one-line human `message` naming the channel, type and field.
struct Rejection {
  std::string reason;   ///< Stable code, lower_snake_case; empty when nothing was rejected.
  std::string message;  ///< Human-readable detail for logs and status_t.last_error.
};

}  // namespace raymcl::service
