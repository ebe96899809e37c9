// raymcl-import: an RGB-D recording folder (7-Scenes or TUM RGB-D) as an LCM log that
// raymcl-replay, raymcl-eval and raymcl-vo read like a live recording: KINECT_FRAME per frame
// (depth DEPTH_MM, zlib; colour optional), KINECT_REL_ODOMETRY (VO synthesized from the ground
// truth, optional) and GROUND_TRUTH (the body pose), at the recording's own times
// (tools/import/README.md). Exit codes: 0 success, 1 a bad or unwritable file, 2 bad arguments.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "atomic_output_file.hpp"
#include "colour_image_file.hpp"
#include "command_line.hpp"
#include "depth_png.hpp"
#include "ground_truth.hpp"
#include "import_options.hpp"
#include "lcm_output.hpp"
#include "progress_bar.hpp"
#include "raymcl/depth_renderer.hpp"
#include "raymcl/map.hpp"
#include "raymcl/mesh_io.hpp"
#include "raymcl/service/kinect_frame_encoder.hpp"
#include "raymcl/service/trajectory_metrics.hpp"
#include "raymcl/service/tum_trajectory.hpp"
#include "rigid_transform_file.hpp"
#include "text_format.hpp"
#include "vo_dropout_bursts.hpp"
#include "vo_simulator.hpp"

namespace {

using namespace raymcl;
using namespace raymcl::import;

constexpr const char* kProgram = "raymcl-import";

/// The colour half of a frame: a JPEG file passes through as VIDEO_RGB_JPEG (no generation
/// loss, a tenth of the bytes), anything else is decoded to VIDEO_RGB.
struct Colour {
  std::vector<std::uint8_t> bytes;
  service::ColourPayload payload;
};

Colour colour_of(const recording::PosedDepthFrame& frame) {
  if (frame.colour_path.empty())
    throw std::runtime_error(frame.name + ": no colour image beside it (--rgb)");
  Colour c;
  service::RgbImage decoded;
  const std::vector<std::uint8_t> file = recording::read_file_bytes(frame.colour_path);
  if (file.size() >= 2 && file[0] == 0xff && file[1] == 0xd8) {
    if (!recording::is_complete_jpeg(file) ||
        !recording::decode_colour_bytes(file.data(), file.size(), decoded))
      throw std::runtime_error(frame.colour_path + ": truncated or undecodable JPEG");
    c.bytes = file;
    c.payload.format = kinect::image_msg_t::VIDEO_RGB_JPEG;
  } else {
    decoded = recording::read_colour_image(frame.colour_path);
    c.bytes = std::move(decoded.rgb);
    c.payload.format = kinect::image_msg_t::VIDEO_RGB;
  }
  c.payload.width = decoded.width;
  c.payload.height = decoded.height;
  c.payload.bytes = c.bytes;
  return c;
}

/// How much of a frame a map explains: the share of valid depth pixels whose ray-cast depth at
/// the true pose agrees within the tolerance (and, of those that do not, how many miss the map).
struct MapAgreement {
  double agree = 0.0;  ///< Share of valid pixels within tolerance.
  double miss = 0.0;   ///< Share of valid pixels whose ray hits nothing.
};

MapAgreement agreement(const DepthRenderer& renderer, const recording::PosedDepthFrame& frame,
                       const Pose3d& T_map_cam, double tolerance_m, RenderedImage& image) {
  renderer.render(T_map_cam, image);
  std::size_t valid = 0, agree = 0, miss = 0;
  for (std::size_t i = 0; i < image.depth_m.size(); ++i) {
    if (frame.depth.depth_mm[i] == 0) continue;
    ++valid;
    if (!std::isfinite(image.depth_m[i]))
      ++miss;
    else if (std::abs(1e-3 * frame.depth.depth_mm[i] - image.depth_m[i]) <= tolerance_m)
      ++agree;
  }
  if (valid == 0) return {};
  return {static_cast<double>(agree) / static_cast<double>(valid),
          static_cast<double>(miss) / static_cast<double>(valid)};
}

Pose3d delta_of(const fovis::update_t& update) {
  return make_pose({update.translation[0], update.translation[1], update.translation[2]},
                   Eigen::Quaterniond(update.rotation[0], update.rotation[1], update.rotation[2],
                                      update.rotation[3]));
}

int run(const ImportOptions& o) {
  const std::unique_ptr<recording::FrameReader> reader =
      recording::open_recording(o.source, o.reading);
  const Pose3d T_out_in =
      o.transform.empty() ? Pose3d::Identity() : recording::read_rigid_transform(o.transform);
  const std::vector<service::StampedPose> truth =
      recording::transform_poses(reader->poses(), T_out_in);
  std::vector<std::int64_t> utimes;
  std::vector<Pose3d> T_map_cam;
  for (const auto& p : truth) {
    if (!utimes.empty() && p.utime <= utimes.back())
      throw std::runtime_error(reader->source() + ": frame times do not increase (t = " +
                               recording::seconds_text(p.utime) + ")");
    utimes.push_back(p.utime);
    T_map_cam.push_back(p.T_map_cam);
  }
  // GROUND_TRUTH carries the body: the camera on the default mount (docs/frames.md).
  const Pose3d T_cam_body = default_T_body_cam().inverse();
  std::vector<Pose3d> T_map_body;
  for (const Pose3d& T : T_map_cam) T_map_body.push_back(T * T_cam_body);
  const std::vector<bot_core::pose_t> ground_truth = sim::ground_truth_messages(utimes, T_map_body);
  const sim::VoSimulator vo(o.vo_noise, sim::schedule_vo_bursts(o.vo_noise.bursts, utimes.front(),
                                                                utimes.back(), o.vo_noise.seed));
  std::unique_ptr<Map> check_map;
  std::unique_ptr<DepthRenderer> check_renderer;
  if (!o.check_map.empty()) {
    check_map = std::make_unique<Map>(load_mesh(o.check_map));
    DepthRendererOptions render;
    render.normals = false;
    render.colors = false;
    check_renderer = std::make_unique<DepthRenderer>(*check_map, reader->intrinsics(), render);
  }
  std::vector<MapAgreement> agreements;
  RenderedImage check_image;

  tools::AtomicOutputFile log_file(o.out_log);
  std::vector<service::StampedPose> dead_reckoned;
  std::size_t vo_messages = 0, vo_valid = 0, colour_frames = 0;
  log_file.write([&](const std::string& path) {
    sim::LcmLogOutput log(path);
    tools::ProgressBar progress("import", reader->size(), !o.quiet);
    std::size_t k = 0;
    while (std::optional<recording::PosedDepthFrame> frame = reader->next()) {
      const std::int64_t utime = utimes[k];
      std::optional<Colour> colour;
      if (o.rgb) colour = colour_of(*frame);
      service::DepthEncoding encoding;
      encoding.zlib_level = o.zlib_level;
      const kinect::frame_msg_t msg = service::encode_kinect_frame(
          utime, frame->depth.width, frame->depth.height, frame->depth.depth_mm.data(),
          colour ? colour->payload : service::ColourPayload{}, encoding);
      colour_frames += colour.has_value();
      log.write(o.channel_frame, utime, sim::encode_message(msg));
      if (o.vo) {
        if (k == 0) {
          dead_reckoned.push_back({utime, T_map_cam[0]});
        } else {
          const std::optional<fovis::update_t> update =
              vo.update(k, utimes[k - 1], utime, T_map_cam[k - 1].inverse() * T_map_cam[k]);
          Pose3d T = dead_reckoned.back().T_map_cam;
          if (update) {
            log.write(o.channel_vo, utime, sim::encode_message(*update));  // After its frame.
            ++vo_messages;
            if (update->estimate_status == fovis::update_t::ESTIMATE_VALID) {
              ++vo_valid;
              T = T * delta_of(*update);
            }
          }
          dead_reckoned.push_back({utime, T});
        }
      }
      log.write(o.channel_gt, utime, sim::encode_message(ground_truth[k]));
      if (check_renderer)
        agreements.push_back(
            agreement(*check_renderer, *frame, T_map_cam[k], o.check_tolerance_m, check_image));
      progress.update(++k);
    }
    progress.finish();
  });
  std::optional<tools::AtomicOutputFile> gt_file, vo_file;
  if (!o.gt_tum.empty()) {
    gt_file.emplace(o.gt_tum);
    gt_file->write([&](const std::string& path) { service::write_tum(path, truth); });
  }
  if (!o.vo_tum.empty()) {
    vo_file.emplace(o.vo_tum);
    vo_file->write([&](const std::string& path) { service::write_tum(path, dead_reckoned); });
  }
  log_file.commit();
  if (gt_file) gt_file->commit();
  if (vo_file) vo_file->commit();

  const Intrinsics& K = reader->intrinsics();
  const double span_s = 1e-6 * static_cast<double>(utimes.back() - utimes.front());
  double travelled = 0.0;
  for (std::size_t k = 1; k < T_map_cam.size(); ++k)
    travelled += (T_map_cam[k].translation() - T_map_cam[k - 1].translation()).norm();
  std::cout << o.out_log << ": " << utimes.size() << " frames " << K.width << "x" << K.height
            << " of " << reader->source() << ", "
            << tools::format("t = %.3f .. %.3f s (%.1f Hz), %.2f m of camera path",
                             1e-6 * static_cast<double>(utimes.front()),
                             1e-6 * static_cast<double>(utimes.back()),
                             span_s > 0 ? (utimes.size() - 1) / span_s : 0.0, travelled)
            << (colour_frames ? ", with colour" : "") << "\n";
  if (o.vo) {
    std::vector<double> errors;
    for (std::size_t k = 0; k < dead_reckoned.size(); ++k)
      errors.push_back(
          (dead_reckoned[k].T_map_cam.translation() - T_map_cam[k].translation()).norm());
    std::cout << tools::format(
        "  synthetic VO: %zu updates (%zu valid); dead-reckoned from the first true pose: "
        "median error %.3f m, final %.3f m (%.1f%% of the path)\n",
        vo_messages, vo_valid, service::median_of(errors), errors.back(),
        travelled > 0 ? 100.0 * errors.back() / travelled : 0.0);
  }
  if (!agreements.empty()) {
    std::vector<double> agree, miss;
    for (const auto& a : agreements) {
      agree.push_back(100.0 * a.agree);
      miss.push_back(100.0 * a.miss);
    }
    std::cout << tools::format(
        "  %s at the true poses: %.1f%% of the valid depth pixels within %.0f cm of it (median "
        "over frames; first %.1f%%, last %.1f%%, lowest %.1f%%), %.1f%% see no map surface\n",
        o.check_map.c_str(), service::median_of(agree), 100.0 * o.check_tolerance_m, agree.front(),
        agree.back(), *std::min_element(agree.begin(), agree.end()), service::median_of(miss));
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  ImportOptions options;
  if (auto code = tools::parse_command_line<UsageError>(kProgram, parse_import_options, argc, argv,
                                                        options))
    return *code;
  try {
    return run(options);
  } catch (const std::exception& e) {
    std::string what = e.what();
    std::replace(what.begin(), what.end(), '\n', ' ');
    return tools::report_error(kProgram, what, 1);
  }
}
