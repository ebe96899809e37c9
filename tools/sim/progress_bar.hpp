#pragma once
/// \file progress_bar.hpp
/// A one-line progress bar on stderr, drawn only when stderr is a terminal.
#include <chrono>
#include <string>

namespace raymcl::sim {

class ProgressBar {
 public:
  /// Enabled when `enabled` and stderr is a terminal (isatty).
  ProgressBar(int total, bool enabled);
  ~ProgressBar();
  /// Redraws at most 10 times a second (and at the end).
  void update(int done);
  /// Clears the line.
  void finish();

 private:
  int total_;
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace raymcl::sim
