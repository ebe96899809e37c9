// raymcl-sim: RGB-D simulator (README.md "Programs", Fallon et al. §1.5). From a mesh and a
// trajectory (a TUM file or a path generated through free space) renders 640×480 depth and colour
// with a Kinect noise model, simulates visual odometry, and writes an LCM log, publishes live, or
// writes a TUM RGB-D folder, ground truth and point clouds. The work is in the raymcl_sim_tool
// library. Exit codes: 0 success, 1 a bad or unwritable file, 2 bad arguments.
#include <algorithm>
#include <exception>
#include <string>

#include "command_line.hpp"
#include "sim_options.hpp"
#include "simulation.hpp"

namespace {

constexpr const char* kProgram = "raymcl-sim";

/// One line: newlines inside a library's message would break the "one-line error" promise.
std::string one_line(std::string text) {
  std::replace(text.begin(), text.end(), '\n', ' ');
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace raymcl;
  sim::SimOptions options;
  if (const auto code = tools::parse_command_line<tools::UsageError>(
          kProgram, sim::parse_sim_options, argc, argv, options))
    return *code;
  try {
    sim::run_simulation(options);
  } catch (const tools::UsageError& e) {
    return tools::report_error(kProgram, one_line(e.what()), 2);
  } catch (const std::exception& e) {
    return tools::report_error(kProgram, one_line(e.what()), 1);
  }
  return 0;
}
