// raymcl-daemon: localize an RGB-D camera on a live LCM bus (docs/lcm_interface.md).
#include <csignal>
#include <iostream>

#include "daemon.hpp"
#include "raymcl/parallel.hpp"
#include "raymcl/service/localizer_cli.hpp"

namespace po = boost::program_options;
using namespace raymcl;
using namespace raymcl::service;

namespace {
void on_signal(int) { Daemon::request_stop(); }
}  // namespace

int main(int argc, char** argv) {
  po::options_description options("raymcl-daemon [options]");
  options.add_options()("help,h", "show this help")(
      "lcm-url", po::value<std::string>(),
      "LCM URL to listen on (default: LCM's, ttl=0; file://LOG?speed=0 reads a log)")(
      "lcm-out-url", po::value<std::string>(), "LCM URL to publish on (default: the input URL)")(
      "threads", po::value<int>()->default_value(0), "worker threads (0 = all cores)")(
      "max-runtime", po::value<double>()->default_value(0.0),
      "stop after this many seconds (0 = never)")(
      "state-file", po::value<std::string>(),
      "save the last estimate here and, started without an init, resume from it (state.file)")(
      "quiet,q", "no status line on stderr");
  add_localizer_options(options);
  po::variables_map vm;
  LocalizerConfig config;
  if (auto exit_code =
          parse_localizer_command_line(argc, argv, options, "raymcl-daemon", {}, vm, config))
    return *exit_code;
  if (vm.count("lcm-url")) config.lcm_url = vm["lcm-url"].as<std::string>();
  if (vm.count("lcm-out-url")) config.lcm_out_url = vm["lcm-out-url"].as<std::string>();
  if (vm.count("state-file")) config.state.file = vm["state-file"].as<std::string>();
  DaemonOptions daemon_options;
  daemon_options.quiet = vm.count("quiet") > 0;
  daemon_options.max_runtime_s = vm["max-runtime"].as<double>();

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    check_file_input(config.lcm_url);
    ThreadLimit threads(vm["threads"].as<int>());
    Daemon daemon(config, daemon_options);
    if (!daemon_options.quiet)
      std::cerr << "raymcl-daemon: running on map " << config.map_file << "\n";
    return daemon.run();
  } catch (const std::exception& e) {
    std::cerr << "raymcl-daemon: " << e.what() << "\n";
    return 1;
  }
}
