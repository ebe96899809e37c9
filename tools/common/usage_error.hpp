#pragma once
/// \file usage_error.hpp
/// The one exception every tool throws for a bad command line: main turns it into one line on
/// stderr and exit code 2 (tools::parse_command_line, report_error).
#include <stdexcept>

namespace raymcl::tools {

/// A bad command line (exit code 2); the message names the flag or argument.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace raymcl::tools
