#pragma once
/// \file program_runner.hpp
/// Running the built programs from tests: a command with its output, and a fixture with a
/// fresh directory per test that runs one program with stdout and stderr kept apart.
#include <gtest/gtest.h>

#include <string>

namespace raymcl::test {

/// Path of a built program: <build>/bin/<name>.
std::string program_path(const std::string& name);
/// Path under the source tree.
std::string source_path(const std::string& relative);
/// The whole content of a file ("" when it cannot be read).
std::string read_file(const std::string& path);

struct CommandResult {
  int exit_code = -1;
  std::string output;  ///< stdout and stderr, interleaved.
};

/// Runs a shell command; its stdout and stderr are captured together.
CommandResult run_command(const std::string& command);

struct ProgramResult {
  int code = -1;    ///< Exit code (-1 when killed by a signal).
  std::string out;  ///< stdout.
  std::string err;  ///< stderr.
};

/// Runs build/bin/<program> with arguments (paths without spaces); stdout and stderr go through
/// files in scratch_dir so they stay apart.
ProgramResult run_program(const std::string& program, const std::string& args,
                          const std::string& scratch_dir);

/// A failing run: exit code `code` and exactly one stderr line, "<program>: ..." containing
/// `needle` (any text when empty).
void expect_one_line_error(const ProgramResult& r, const std::string& program, int code,
                           const std::string& needle, const std::string& context);

/// A test of one program: SetUp makes a fresh directory named after the test, TearDown removes
/// it; run() starts the program with arguments (paths without spaces) in the shell.
class ProgramTest : public ::testing::Test {
 protected:
  explicit ProgramTest(std::string program) : program_(std::move(program)) {}
  void SetUp() override;
  void TearDown() override;

  /// A path inside this test's directory.
  std::string path(const std::string& name) const { return dir_ + "/" + name; }
  ProgramResult run(const std::string& args) const;
  /// A failing run: exit code `code` and exactly one stderr line, "<program>: ..." containing
  /// `needle`.
  void expect_error(const std::string& args, int code, const std::string& needle) const;

  std::string program_;  ///< e.g. "raymcl-map"
  std::string tool_;     ///< Its full path.
  std::string dir_;      ///< This test's directory.
};

}  // namespace raymcl::test
