// raymcl-replay: the localization pipeline over an LCM log, every frame, as fast as possible,
// deterministic (docs/lcm_interface.md). Same pipeline as raymcl-daemon.
#include <sys/stat.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <lcm/lcm-cpp.hpp>

#include "progress_bar.hpp"
#include "raymcl/parallel.hpp"
#include "raymcl/service/localizer_cli.hpp"
#include "raymcl/service/log_replay.hpp"
#include "raymcl/service/output_publisher.hpp"
#include "raymcl/service/trajectory_metrics.hpp"
#include "raymcl/service/tum_trajectory.hpp"

namespace po = boost::program_options;
using namespace raymcl;
using namespace raymcl::service;

int main(int argc, char** argv) {
  po::options_description options("raymcl-replay --log IN.lcm [options]");
  options.add_options()("help,h", "show this help")(
      "log", po::value<std::string>(),
      "input LCM log (KINECT_FRAME/OPENNI_FRAME, KINECT_REL_ODOMETRY)")(
      "tum-out", po::value<std::string>(), "write one TUM line per processed frame (camera pose)")(
      "out-log", po::value<std::string>(),
      "write RAYMCL_* outputs to this LCM log, input timestamps")(
      "gt", po::value<std::string>(),
      "ground truth (TUM): print median/RMS error and % within 3 sigma")(
      "threads", po::value<int>()->default_value(0), "worker threads (0 = all cores)")(
      "quiet,q", "no progress bar, no summary");
  add_localizer_options(options);
  po::variables_map vm;
  LocalizerConfig config;
  if (auto exit_code =
          parse_localizer_command_line(argc, argv, options, "raymcl-replay", {"log"}, vm, config))
    return *exit_code;
  const std::string log_path = vm["log"].as<std::string>();
  const bool quiet = vm.count("quiet") > 0;
  if (config.init.mode == InitMode::kNone && !quiet)
    std::cerr << "raymcl-replay: no initial pose given (--init-pose, --init-tum, --init-global);"
                 " waiting for RAYMCL_INIT in the log\n";

  std::vector<StampedPose> ground_truth;
  if (vm.count("gt")) {
    try {
      ground_truth = read_tum(vm["gt"].as<std::string>());
    } catch (const std::exception& e) {
      std::cerr << "raymcl-replay: " << e.what() << "\n";
      return 1;
    }
  }
  try {
    check_lcm_log(log_path);  // Before the map is loaded: a wrong path fails at once.
    ThreadLimit threads(vm["threads"].as<int>());
    Localizer localizer(config);
    if (!quiet)
      localizer.set_note_sink(
          [](const std::string& note) { std::cerr << "raymcl-replay: " << note << "\n"; });

    std::ofstream tum;
    if (vm.count("tum-out")) {
      tum.open(vm["tum-out"].as<std::string>());
      if (!tum) throw std::runtime_error(vm["tum-out"].as<std::string>() + ": cannot write");
      tum << "# raymcl-replay estimates: timestamp tx ty tz qx qy qz qw (camera optical frame)\n";
    }
    std::unique_ptr<lcm::LogFile> out_log;
    if (vm.count("out-log")) {
      out_log = std::make_unique<lcm::LogFile>(vm["out-log"].as<std::string>(), "w");
      if (!out_log->good())
        throw std::runtime_error(vm["out-log"].as<std::string>() + ": cannot write LCM log");
    }
    std::int64_t event_number = 0;
    OutputPublisher publisher(config.channels, config.publish,
                              [&](const std::string& channel,
                                  const std::vector<std::uint8_t>& bytes, std::int64_t utime) {
                                if (!out_log) return;
                                lcm::LogEvent event;
                                event.eventnum = event_number++;
                                event.timestamp = utime;
                                event.channel = channel;
                                event.datalen = static_cast<int32_t>(bytes.size());
                                event.data = const_cast<std::uint8_t*>(bytes.data());
                                out_log->writeEvent(&event);
                              });

    FilterStatus final_status = FilterStatus::kInitializing;
    std::int64_t first_log_utime = -1;
    const auto start = std::chrono::steady_clock::now();
    std::vector<StampedEstimate> estimates;
    std::unique_ptr<tools::ProgressBar> progress;
    LogReplayHandlers handlers;
    handlers.on_event = [&](const LogEventView& event) {
      if (first_log_utime < 0) first_log_utime = event.utime;
      if (progress)
        progress->update(event.file_offset,
                         std::to_string(localizer.stats().frames_processed) + " frames");
    };
    handlers.on_output = [&](const LocalizerOutput& out, std::int64_t event_utime) {
      estimates.push_back(
          {out.utime, out.T_map_cam, out.camera_covariance, out.timings.total_ms()});
      if (tum) tum << format_tum_line(out.utime, out.T_map_cam) << '\n';
      publisher.publish_frame(out, localizer.filter(), out.timings.total_ms(), event_utime);
      if (publisher.status_due(event_utime))
        publisher.publish_status(localizer.stats(), localizer.filter(), event_utime,
                                 (event_utime - first_log_utime) * 1e-6);
      final_status = out.estimate.status;
      return ReplayControl::kContinue;
    };
    struct stat st {};
    if (stat(log_path.c_str(), &st) == 0)
      progress = std::make_unique<tools::ProgressBar>(
          "replay", static_cast<std::uint64_t>(st.st_size), !quiet);
    const LogReplayResult replayed = replay_log(log_path, localizer, handlers);
    if (progress) progress->finish();
    if (out_log)
      publisher.publish_status(
          localizer.stats(), localizer.filter(), replayed.last_utime,
          (replayed.last_utime - std::max<std::int64_t>(replayed.first_utime, 0)) * 1e-6);

    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const ServiceStats& s = localizer.stats();
    if (!quiet) {
      std::fprintf(
          stderr,
          "raymcl-replay: %s in %.2f s, %.1f frames/s; odometry %lld received, %lld rejected; "
          "final "
          "status %s, %zu particles\n",
          frames_summary(s).c_str(), seconds, seconds > 0 ? s.frames_processed / seconds : 0.0,
          static_cast<long long>(s.odometry_received), static_cast<long long>(s.odometry_rejected),
          to_string(final_status), localizer.filter().particles().size());
      if (!s.last_error.empty())
        std::fprintf(stderr, "raymcl-replay: last rejection: %s\n", s.last_error.c_str());
    }
    if (!ground_truth.empty()) {
      const RunMetrics m = evaluate_run(estimates, ground_truth);
      // On stdout: the result a user asked for with --gt.
      std::printf(
          "error vs ground truth over %d frames: median %.3f m, RMS %.3f m, median rotation "
          "%.2f deg, %.1f%% within 3 sigma, %s, %.2f ms/frame\n",
          m.matched, m.median_error_m, m.rms_error_m, m.median_rot_deg, 100.0 * m.within_3sigma,
          m.lost ? "LOST" : "not lost", m.ms_per_frame);
    }
    if (s.frames_received == 0) {
      std::string channels;
      for (const std::string& c : raymcl::service::frame_channels(config))
        channels += (channels.empty() ? "" : " or ") + c;
      std::cerr << "raymcl-replay: " << log_path << ": no depth frames on " << channels << "\n";
      return 1;
    }
    // A first run whose every frame is refused fails, saying why (the most frequent reason).
    if (const auto why = nothing_processed(s)) {
      std::cerr << "raymcl-replay: " << log_path << ": " << *why << "\n";
      return 1;
    }
  } catch (const std::exception& e) {
    std::cerr << "raymcl-replay: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
