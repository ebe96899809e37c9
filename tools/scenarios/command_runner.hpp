#pragma once
/// \file command_runner.hpp
/// Running the suite's programs (raymcl-sim, raymcl-replay, raymcl-map) as child processes with
/// their output in a file, and running independent tasks a few at a time.
#include <functional>
#include <string>
#include <vector>

namespace raymcl::scenarios {

struct CommandResult {
  int exit_code = -1;    ///< The program's exit code; -1 when it could not start or was killed.
  double seconds = 0.0;  ///< Wall-clock time it took.
};

/// Runs argv[0] (a path) with argv, stdout and stderr to `output_path` (truncated); waits.
CommandResult run_command(const std::vector<std::string>& argv, const std::string& output_path);

/// Calls task(i) for i in [0, count) on up to `jobs` threads; returns when all are done. Tasks
/// must not throw (report through their own results).
void run_tasks(int count, int jobs, const std::function<void(int)>& task);

/// The last line of a text file that contains `needle` ("" when none).
std::string last_line_with(const std::string& path, const std::string& needle);

}  // namespace raymcl::scenarios
