#include "recording_source.hpp"

#include <cmath>
#include <stdexcept>

#include "log_frame_reader.hpp"
#include "seven_scenes_reader.hpp"
#include "tum_folder_reader.hpp"

namespace po = boost::program_options;

namespace raymcl::recording {

void add_recording_options(po::options_description& options, bool with_log) {
  options.add_options()("frames", po::value<std::string>(),
                        "7-Scenes folder: frame-NNNNNN.depth.png (mm), frame-NNNNNN.pose.txt "
                        "(4x4 camera to world), camera-intrinsics.txt")(
      "tum", po::value<std::string>(),
      "TUM RGB-D folder: depth.txt, depth PNGs at 5000/m, groundtruth.txt (as raymcl-sim "
      "--tum-dir writes it)");
  if (with_log)
    options.add_options()("log", po::value<std::string>(),
                          "LCM log: depth frames (kinect.frame_msg_t on --channel) ...")(
        "poses", po::value<std::string>(),
        "... posed by this TUM trajectory (camera optical frame)")(
        "channel", po::value<std::string>()->default_value("KINECT_FRAME"),
        "depth channel of --log");
  options.add_options()("first", po::value<int>(), "first frame number used (default: the first)")(
      "last", po::value<int>(), "last frame number used, inclusive (default: the last)")(
      "step", po::value<int>()->default_value(1), "use every K-th frame from --first")(
      "intrinsics", po::value<std::string>(),
      "W,H,FX,FY,CX,CY of the depth camera (overrides the recording's own)")(
      "depth-scale", po::value<double>(),
      "raw depth value of one metre in the PNGs (default 1000 for --frames, 5000 for --tum)")(
      "rate", po::value<double>()->default_value(30.0),
      "--frames: frame i was taken at i / rate s")("start-utime",
                                                   po::value<std::int64_t>()->default_value(0),
                                                   "--frames: time of frame 0 (microseconds)");
}

RecordingSource parse_recording_source(const po::variables_map& vm, bool with_log) {
  const int sources = static_cast<int>(vm.count("frames") + vm.count("tum") + vm.count("log"));
  if (sources != 1)
    throw std::invalid_argument(std::string(sources == 0 ? "give the recording" : "give only one") +
                                ": --frames DIR, --tum DIR" +
                                (with_log ? " or --log LOG --poses TUM" : " (not both)"));
  RecordingSource s;
  if (vm.count("frames")) {
    s.kind = RecordingSource::Kind::kSevenScenes;
    s.path = vm["frames"].as<std::string>();
  } else if (vm.count("tum")) {
    s.kind = RecordingSource::Kind::kTumFolder;
    s.path = vm["tum"].as<std::string>();
  } else {
    s.kind = RecordingSource::Kind::kLog;
    s.path = vm["log"].as<std::string>();
    if (!vm.count("poses"))
      throw std::invalid_argument("--log needs --poses TUM (the camera pose of each frame)");
    s.poses = vm["poses"].as<std::string>();
  }
  if (vm.count("poses") && s.kind != RecordingSource::Kind::kLog)
    throw std::invalid_argument("--poses goes with --log (folders carry their own poses)");
  return s;
}

RecordingOptions parse_recording_options(const po::variables_map& vm) {
  RecordingOptions o;
  if (vm.count("first")) o.selection.first = vm["first"].as<int>();
  if (vm.count("last")) o.selection.last = vm["last"].as<int>();
  o.selection.step = vm["step"].as<int>();
  o.selection.check();
  if (vm.count("intrinsics")) {
    try {
      o.intrinsics = Intrinsics::parse(vm["intrinsics"].as<std::string>());
    } catch (const std::exception& e) {
      throw std::invalid_argument(std::string("--intrinsics: ") + e.what());
    }
  }
  if (vm.count("depth-scale")) {
    const double scale = vm["depth-scale"].as<double>();
    if (!(scale > 0.0) || !std::isfinite(scale))
      throw std::invalid_argument("--depth-scale must be a positive number");
    o.depth_units_per_metre = scale;
  }
  o.rate_hz = vm["rate"].as<double>();
  if (!(o.rate_hz > 0.0) || !std::isfinite(o.rate_hz) || o.rate_hz > 1e5)
    throw std::invalid_argument("--rate must be in (0, 100000] Hz");
  o.start_utime = vm["start-utime"].as<std::int64_t>();
  if (o.start_utime < 0) throw std::invalid_argument("--start-utime must be >= 0");
  if (vm.count("channel")) o.channel = vm["channel"].as<std::string>();
  return o;
}

std::unique_ptr<FrameReader> open_recording(const RecordingSource& source,
                                            const RecordingOptions& options) {
  switch (source.kind) {
    case RecordingSource::Kind::kSevenScenes:
      return std::make_unique<SevenScenesReader>(source.path, options);
    case RecordingSource::Kind::kTumFolder:
      return std::make_unique<TumFolderReader>(source.path, options);
    case RecordingSource::Kind::kLog:
      return std::make_unique<LogFrameReader>(source.path, source.poses, options);
  }
  throw std::logic_error("open_recording: unknown kind");
}

}  // namespace raymcl::recording
