#include "program_runner.hpp"

#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "test_support.hpp"

namespace raymcl::test {

std::string program_path(const std::string& name) {
  return std::string(RAYMCL_BINARY_DIR) + "/bin/" + name;
}

std::string source_path(const std::string& relative) {
  return std::string(RAYMCL_SOURCE_DIR) + "/" + relative;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

CommandResult run_command(const std::string& command) {
  CommandResult result;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return result;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof(buf), pipe)) > 0) result.output.append(buf, n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

void ProgramTest::SetUp() {
  tool_ = program_path(program_);
  ASSERT_TRUE(std::filesystem::exists(tool_)) << tool_ << " not built";
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  dir_ = temp_dir(program_ + "_" + info->test_suite_name() + "_" + info->name());
}

void ProgramTest::TearDown() { std::filesystem::remove_all(dir_); }

ProgramResult run_program(const std::string& program, const std::string& args,
                          const std::string& scratch_dir) {
  const std::string out = scratch_dir + "/stdout.txt", err = scratch_dir + "/stderr.txt";
  const int status =
      std::system((program_path(program) + " " + args + " >" + out + " 2>" + err).c_str());
  ProgramResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_file(out);
  r.err = read_file(err);
  return r;
}

void expect_one_line_error(const ProgramResult& r, const std::string& program, int code,
                           const std::string& needle, const std::string& context) {
  EXPECT_EQ(r.code, code) << context << "\n" << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << context << "\n" << r.err;
  EXPECT_EQ(r.err.rfind(program + ": ", 0), 0u) << r.err;
  if (!needle.empty()) {
    EXPECT_NE(r.err.find(needle), std::string::npos) << context << "\n" << r.err;
  }
}

ProgramResult ProgramTest::run(const std::string& args) const {
  return run_program(program_, args, dir_);
}

void ProgramTest::expect_error(const std::string& args, int code, const std::string& needle) const {
  expect_one_line_error(run(args), program_, code, needle, args);
}

}  // namespace raymcl::test
