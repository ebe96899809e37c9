// raymcl-eval: Monte Carlo evaluation (README.md "Programs", Fallon et al. §1.4): the localizer
// over one log for particle counts × seeds, each run in its own process, scored against ground
// truth; a markdown table on stdout, per-run JSON, and Fallon et al.'s figs. 1.5/1.6 as PNGs.
#include <sys/stat.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <iostream>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <thread>
#include <type_traits>

#include "command_line.hpp"
#include "eval_options.hpp"
#include "eval_plots.hpp"
#include "eval_report.hpp"
#include "eval_run.hpp"
#include "progress_bar.hpp"
#include "raymcl/parallel.hpp"
#include "raymcl/service/tum_trajectory.hpp"
#include "run_pool.hpp"

using namespace raymcl;
using namespace raymcl::eval;

namespace {

// Records a child sends: frames done (int64), its RunResult (raw bytes: same binary), an error.
constexpr char kProgress = 'P', kResult = 'R', kError = 'E';
static_assert(std::is_trivially_copyable_v<RunResult>, "RunResult goes through a pipe as bytes");

constexpr const char* kProgram = "raymcl-eval";

int fail(const std::string& what, int code) { return tools::report_error(kProgram, what, code); }

/// Depth frames in the log on the configured channels; throws naming the file when unreadable.
std::int64_t count_frames(const std::string& path, const service::LocalizerConfig& config) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode))
    throw std::runtime_error(path + ": no such log file");
  lcm::LogFile log(path, "r");
  if (!log.good()) throw std::runtime_error(path + ": cannot open LCM log");
  std::int64_t frames = 0;
  while (const lcm::LogEvent* event = log.readNextEvent())
    if (service::frame_camera(config, event->channel)) ++frames;
  return frames;
}

std::string base_name(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

}  // namespace

int main(int argc, char** argv) {
  EvalOptions options;
  if (const auto code =
          tools::parse_command_line<UsageError>(kProgram, parse_eval_options, argc, argv, options))
    return *code;
  const service::LocalizerConfig& base = options.config;
  if (base.map_file.empty()) return fail("no map given (--map, or map.file in --config)", 2);

  // Everything that can be checked without starting Embree/TBB is checked here, once, so that a
  // bad file is one clear error instead of one per child (and the parent stays fork-safe).
  std::vector<service::StampedPose> truth;
  std::int64_t log_frames = 0;
  try {
    truth = service::read_tum(options.gt_path);
    std::sort(truth.begin(), truth.end(),
              [](const auto& a, const auto& b) { return a.utime < b.utime; });
    if (!base.init.tum_file.empty()) service::read_tum(base.init.tum_file);
    log_frames = count_frames(options.log_path, base);
    if (log_frames == 0) {
      std::string channels;
      for (const std::string& c : service::frame_channels(base))
        channels += (channels.empty() ? "" : " or ") + c;
      throw std::runtime_error(options.log_path + ": no depth frames on " + channels);
    }
    load_mesh(base.map_file, base.mesh);
  } catch (const std::exception& e) {
    return fail(e.what(), 1);
  }

  // Runs, longest (most particles) first so the pool finishes together; reported in count order.
  std::vector<int> counts = options.particle_counts;
  std::sort(counts.begin(), counts.end());
  counts.erase(std::unique(counts.begin(), counts.end()), counts.end());
  std::vector<RunSpec> specs;
  for (auto it = counts.rbegin(); it != counts.rend(); ++it)
    for (int r = 0; r < options.runs; ++r)
      specs.push_back({*it, base.filter.seed + static_cast<std::uint64_t>(r)});
  const int hardware = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const int jobs =
      std::min<int>(options.jobs > 0 ? options.jobs : hardware, static_cast<int>(specs.size()));

  if (!options.quiet) {
    std::cerr << "raymcl-eval: " << specs.size() << " runs (" << counts.size()
              << " particle counts x " << options.runs << " seeds from " << base.filter.seed
              << "), " << log_frames << " frames each, " << jobs << " at a time; KLD adaptation "
              << (options.adaptive ? "on" : "off");
    if (options.init_from_gt) std::cerr << "; starting at the first ground-truth pose";
    std::cerr << "\n";
  }

  std::vector<RunRecord> records(specs.size());
  std::vector<std::int64_t> progress(specs.size(), 0);
  for (std::size_t i = 0; i < specs.size(); ++i) records[i].spec = specs[i];
  int finished = 0;
  tools::ProgressBar bar("eval", static_cast<std::uint64_t>(log_frames) * specs.size(),
                         !options.quiet);
  std::int64_t frames_done = 0;

  PoolCallbacks callbacks;
  callbacks.child = [&](int task, ChildChannel& channel) -> int {
    try {
      // Parallel runs each get one thread: processes, not threads, share the cores.
      ThreadLimit threads(jobs > 1 ? 1 : 0);
      const service::LocalizerConfig config = run_config(base, specs[task], options.adaptive);
      const RunResult result =
          run_once(config, specs[task], options.log_path, truth, options.metrics,
                   [&](std::int64_t frames) { channel.send(kProgress, &frames, sizeof frames); });
      channel.send(kResult, &result, sizeof result);
      return 0;
    } catch (const std::exception& e) {
      channel.send(kError, e.what());
      return 1;
    }
  };
  callbacks.on_record = [&](int task, char type, const std::string& payload) {
    if (type == kProgress && payload.size() == sizeof(std::int64_t)) {
      std::int64_t frames = 0;
      std::memcpy(&frames, payload.data(), sizeof frames);
      frames_done += frames - progress[task];
      progress[task] = frames;
    } else if (type == kResult && payload.size() == sizeof(RunResult)) {
      std::memcpy(&records[task].result, payload.data(), sizeof(RunResult));
      records[task].ok = true;
    } else if (type == kError) {
      records[task].error = payload;
    }
    bar.update(static_cast<std::uint64_t>(frames_done),
               std::to_string(finished) + "/" + std::to_string(specs.size()) + " runs");
  };
  callbacks.on_exit = [&](int task, int status) {
    ++finished;
    frames_done += log_frames - progress[task];
    progress[task] = log_frames;
    RunRecord& r = records[task];
    if (r.ok && !(WIFEXITED(status) && WEXITSTATUS(status) == 0)) r.ok = false;
    if (!r.ok && r.error.empty())
      r.error = WIFSIGNALED(status) ? std::string("killed by signal ") + strsignal(WTERMSIG(status))
                                    : "exited with code " + std::to_string(WEXITSTATUS(status)) +
                                          " without a result";
    bar.update(static_cast<std::uint64_t>(frames_done),
               std::to_string(finished) + "/" + std::to_string(specs.size()) + " runs");
  };
  try {
    run_in_processes(static_cast<int>(specs.size()), jobs, callbacks);
  } catch (const std::exception& e) {
    return fail(e.what(), 1);
  }
  bar.finish();

  std::sort(records.begin(), records.end(), [](const RunRecord& a, const RunRecord& b) {
    return a.spec.particles != b.spec.particles ? a.spec.particles < b.spec.particles
                                                : a.spec.seed < b.spec.seed;
  });
  const std::vector<CountSummary> rows = summarize(records);
  write_markdown_table(std::cout, rows);
  std::cout.flush();

  try {
    if (!options.json_path.empty()) {
      std::ofstream json(options.json_path);
      if (!json) throw std::runtime_error(options.json_path + ": cannot write");
      write_runs_json(json, records);
      if (!json.flush()) throw std::runtime_error(options.json_path + ": cannot write");
    }
    if (!options.plot_dir.empty()) {
      PlotOptions plot;
      plot.width = options.plot_width;
      plot.height = options.plot_height;
      plot.subtitle = base_name(options.log_path);
      write_eval_plots(options.plot_dir, records, rows, plot);
    }
  } catch (const std::exception& e) {
    return fail(e.what(), 1);
  }

  int failed = 0;
  const RunRecord* first_failure = nullptr;
  for (const RunRecord& r : records)
    if (!r.ok && ++failed == 1) first_failure = &r;
  if (failed > 0)
    return fail(std::to_string(failed) + " of " + std::to_string(records.size()) +
                    " runs failed; first (" + std::to_string(first_failure->spec.particles) +
                    " particles, seed " + std::to_string(first_failure->spec.seed) +
                    "): " + first_failure->error,
                1);
  return 0;
}
