// raymcl-view: pictures of a localization run (README.md "Programs"): measured vs simulated depth
// of one frame (Fallon et al. fig. 1.3), and the particle cloud and trajectories over a top-down
// map slice.
#include "canvas.hpp"
#include "command_line.hpp"
#include "depth_view.hpp"
#include "frame_replay.hpp"
#include "map_view.hpp"
#include "png_file.hpp"
#include "raymcl/map.hpp"
#include "raymcl/parallel.hpp"
#include "view_options.hpp"

using namespace raymcl;
using namespace raymcl::view;

namespace {

constexpr const char* kProgram = "raymcl-view";

int fail(const std::string& what, int code) { return tools::report_error(kProgram, what, code); }

std::string base_name(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

void run_depth(const ViewOptions& o) {
  ThreadLimit threads(o.threads);
  service::Localizer localizer(o.config);
  const ReplayedFrame frame = replay_to_frame(localizer, o.log_path, o.frame);
  DepthViewOptions options;
  options.size = o.size;
  options.pose = o.pose;
  tools::save_png(o.out_path, render_depth_view(localizer, frame, options));
}

void run_map(const ViewOptions& o) {
  Map map(load_mesh(o.config.map_file, o.config.mesh));
  MapViewData data;
  data.mesh = &map.mesh();
  std::unique_ptr<FreeSpace> free_space;
  if (o.free_space) {
    // The same free space the localizer samples from (global init, recovery).
    free_space = std::make_unique<FreeSpace>(map, service::localizer_free_space_options(o.config));
    data.free_space = free_space.get();
  }
  if (!o.estimate_tum.empty()) {
    data.estimate = service::read_tum(o.estimate_tum);
    data.estimate_label = "estimate: " + base_name(o.estimate_tum);
  }
  if (!o.truth_tum.empty()) {
    data.truth = service::read_tum(o.truth_tum);
    data.truth_label = "ground truth: " + base_name(o.truth_tum);
  }
  if (!o.particles_log.empty())
    data.cloud = read_logged_cloud(o.particles_log, o.config.channels, o.frame);
  if (o.frame >= 0 && !data.cloud && data.estimate.empty() && data.truth.empty())
    throw std::invalid_argument("--frame needs --tum, --gt or --particles-log");
  if (o.frame >= 0 && !data.cloud) {
    const auto n = static_cast<std::int64_t>(std::max(data.estimate.size(), data.truth.size()));
    if (o.frame >= n)
      throw std::runtime_error("--frame " + std::to_string(o.frame) +
                               " is past the trajectories' " + std::to_string(n) + " poses");
  }
  data.frame = o.frame;
  MapViewOptions options;
  options.size = o.size;
  options.height = o.height;
  options.title = base_name(o.config.map_file) + ": top-down, cut at camera height";
  tools::save_png(o.out_path, render_map_view(data, options));
}

}  // namespace

int main(int argc, char** argv) {
  ViewOptions options;
  if (const auto code =
          tools::parse_command_line<UsageError>(kProgram, parse_view_options, argc, argv, options))
    return *code;
  try {
    if (options.mode == ViewMode::kDepth)
      run_depth(options);
    else
      run_map(options);
  } catch (const std::invalid_argument& e) {
    return fail(e.what(), 2);
  } catch (const std::exception& e) {
    return fail(e.what(), 1);
  }
  return 0;
}
