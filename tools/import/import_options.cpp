#include "import_options.hpp"

#include <boost/program_options.hpp>
#include <sstream>

#include "parse_options.hpp"
#include "vo_noise_flags.hpp"

namespace po = boost::program_options;

namespace raymcl::import {

std::optional<ImportOptions> parse_import_options(int argc, const char* const* argv,
                                                  std::string& help_out) {
  ImportOptions o;
  po::options_description input("recording");
  recording::add_recording_options(input, false);
  po::options_description output("outputs");
  output.add_options()("out-log", po::value<std::string>(), "the LCM log to write")(
      "rgb", "colour in each frame (JPEG files as VIDEO_RGB_JPEG, PNG as VIDEO_RGB)")(
      "vo", po::value<std::string>()->default_value("none"),
      "none, or synthetic: VO from the ground-truth motion with the noise below")(
      "gt-tum", po::value<std::string>(), "write the ground-truth camera poses (TUM)")(
      "vo-tum", po::value<std::string>(),
      "write the synthetic VO dead-reckoned from the first true pose (TUM)")(
      "transform", po::value<std::string>(),
      "4x4 T_out_in (raymcl-map fuse's MAP.transform.txt): poses into that map's frame")(
      "check-map", po::value<std::string>(),
      "mesh (in the frame of the poses written): print how much of each frame's depth it explains "
      "at the true pose")("check-tolerance",
                          po::value<double>()->default_value(o.check_tolerance_m, "0.05"),
                          "--check-map: a pixel agrees within this (m)")(
      "zlib-level", po::value<int>()->default_value(o.zlib_level), "depth compression 1..9")(
      "seed", po::value<std::uint64_t>()->default_value(1), "seed of the VO noise")(
      "channel-frame", po::value<std::string>()->default_value(o.channel_frame), "frame channel")(
      "channel-vo", po::value<std::string>()->default_value(o.channel_vo), "VO channel")(
      "channel-gt", po::value<std::string>()->default_value(o.channel_gt), "ground-truth channel")(
      "quiet,q", "no progress bar")("help,h", "show this help");
  po::options_description all(
      "usage: raymcl-import (--frames DIR | --tum DIR) --out-log OUT.lcm [options]\n"
      "An RGB-D recording folder as an LCM log: KINECT_FRAME (depth mm, zlib), GROUND_TRUTH "
      "(body pose),\noptionally KINECT_REL_ODOMETRY. Exit codes: 0 success, 1 bad or unwritable "
      "file, 2 bad arguments");
  all.add(input).add(output).add(sim::vo_noise_flags());
  po::variables_map vm;
  if (!tools::parse_options<UsageError>(argc, argv, all, vm, help_out)) return std::nullopt;
  try {
    o.source = recording::parse_recording_source(vm, false);
    o.reading = recording::parse_recording_options(vm);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  o.vo_noise = sim::parse_vo_noise_flags(vm);
  o.vo_noise.seed = vm["seed"].as<std::uint64_t>();
  if (!vm.count("out-log")) throw UsageError("--out-log OUT.lcm is required");
  o.out_log = vm["out-log"].as<std::string>();
  o.rgb = vm.count("rgb") > 0;
  o.reading.colour = false;  // Colour is read per frame (a JPEG passes through undecoded).
  const std::string vo = vm["vo"].as<std::string>();
  if (vo != "none" && vo != "synthetic")
    throw UsageError("--vo: expected none or synthetic, got '" + vo + "'");
  o.vo = vo == "synthetic";
  if (vm.count("gt-tum")) o.gt_tum = vm["gt-tum"].as<std::string>();
  if (vm.count("vo-tum")) o.vo_tum = vm["vo-tum"].as<std::string>();
  if (!o.vo_tum.empty() && !o.vo) throw UsageError("--vo-tum needs --vo synthetic");
  if (vm.count("transform")) o.transform = vm["transform"].as<std::string>();
  if (vm.count("check-map")) o.check_map = vm["check-map"].as<std::string>();
  o.check_tolerance_m = vm["check-tolerance"].as<double>();
  if (!(o.check_tolerance_m > 0.0) || o.check_tolerance_m > 10.0)
    throw UsageError("--check-tolerance must be in (0, 10] m");
  o.zlib_level = vm["zlib-level"].as<int>();
  if (o.zlib_level < 1 || o.zlib_level > 9) throw UsageError("--zlib-level must be in 1..9");
  o.channel_frame = vm["channel-frame"].as<std::string>();
  o.channel_vo = vm["channel-vo"].as<std::string>();
  o.channel_gt = vm["channel-gt"].as<std::string>();
  for (const auto* channel : {&o.channel_frame, &o.channel_vo, &o.channel_gt})
    if (channel->empty() || channel->size() >= 64)
      throw UsageError("channel names must have 1 to 63 characters");
  o.quiet = vm.count("quiet") > 0;
  return o;
}

}  // namespace raymcl::import
