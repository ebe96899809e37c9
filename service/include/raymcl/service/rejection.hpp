#pragma once
/// \file rejection.hpp
/// Why an input from the bus was refused: "a bad message is counted, reported on RAYMCL_STATUS,
/// and skipped" (docs/lcm_interface.md).
#include <string>

#include "raymcl/service/reason.hpp"

namespace raymcl::service {

/// A refusal: a reason from the table (reason.hpp), which the status counters aggregate, and a
/// one-line human `message` naming the channel, type and field.
struct Rejection {
  Reason reason = Reason::kNone;  ///< kNone when nothing was rejected.
  std::string message;            ///< Human-readable detail for logs and status_t.last_error.

  /// The message, or the reason's name when there is none.
  std::string text() const { return message.empty() ? std::string(name(reason)) : message; }
};

}  // namespace raymcl::service
