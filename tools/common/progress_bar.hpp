#pragma once
/// \file progress_bar.hpp
/// A one-line progress bar on stderr, shown only when stderr is a terminal.
#include <chrono>
#include <cstdint>
#include <string>

namespace raymcl::tools {

class ProgressBar {
 public:
  /// total = 0: unknown (shows a count). Disabled when stderr is not a terminal or `enabled` is
  /// false.
  ProgressBar(std::string label, std::uint64_t total, bool enabled = true);
  ~ProgressBar();
  /// Sets the current position; redraws at most 10 times a second.
  void update(std::uint64_t done, const std::string& note = {});
  /// Clears the line.
  void finish();

 private:
  std::string label_;
  std::uint64_t total_;
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace raymcl::tools
