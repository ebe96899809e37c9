#include "simulation.hpp"

#include <algorithm>
#include <chrono>
#include <climits>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "ground_truth.hpp"
#include "lcm_output.hpp"
#include "paced_writer.hpp"
#include "pcd_writer.hpp"
#include "progress_bar.hpp"
#include "raymcl/depth_renderer.hpp"
#include "raymcl/kinect_noise.hpp"
#include "raymcl/map.hpp"
#include "raymcl/mesh_io.hpp"
#include "raymcl/ordered_pipeline.hpp"
#include "raymcl/parallel.hpp"
#include "raymcl/service/kinect_frame_encoder.hpp"
#include "raymcl/service/tum_trajectory.hpp"
#include "run_info.hpp"
#include "sim_trajectory.hpp"
#include "tum_dataset_writer.hpp"
#include "vo_simulator.hpp"
#include "wheel_odometry.hpp"
#include "world_builder.hpp"

namespace raymcl::sim {

namespace {

namespace fs = std::filesystem;

// Rendering reaches past any sensor range so the colour camera sees the far walls too; 65 m is
// the largest depth uint16 millimetres can carry.
constexpr float kRenderRange = 65.0f;

/// Fails early (before a long run) when an output file cannot be written.
void check_writable(const std::string& path) {
  std::ofstream probe(path, std::ios::app);
  if (!probe) throw std::runtime_error(path + ": cannot write");
}

std::unique_ptr<Map> load_map(const MapSource& source) {
  try {
    return std::make_unique<Map>(load_mesh(source.path, source.mesh));
  } catch (const std::exception& e) {
    const std::string what = e.what();
    throw std::runtime_error(what.rfind(source.path, 0) == 0 ? what : source.path + ": " + what);
  }
}

/// The walk as polylines of camera and of body positions, broken at each kidnap.
std::vector<std::vector<Eigen::Vector2d>> path_pieces(const Trajectory& t) {
  std::vector<std::vector<Eigen::Vector2d>> pieces;
  std::size_t begin = 0;
  const auto cut = [&](std::size_t end) {
    std::vector<Eigen::Vector2d> camera, body;
    for (std::size_t k = begin; k < end; ++k) {
      camera.push_back(t.T_map_cam[k].translation().head<2>());
      body.push_back(t.T_map_body[k].translation().head<2>());
    }
    if (!camera.empty()) pieces.push_back(std::move(camera)), pieces.push_back(std::move(body));
    begin = end;
  };
  for (const KidnapEvent& e : t.kidnaps) cut(static_cast<std::size_t>(e.frame));
  cut(t.T_map_cam.size());
  return pieces;
}

/// The outputs that take encoded LCM messages, opened before the work so a bad path fails at once.
std::vector<std::unique_ptr<LcmOutput>> open_lcm_outputs(const OutputOptions& out) {
  std::vector<std::unique_ptr<LcmOutput>> outputs;
  if (!out.out_log.empty()) outputs.push_back(std::make_unique<LcmLogOutput>(out.out_log));
  if (out.publish) {
    try {
      outputs.push_back(std::make_unique<LcmBusOutput>(out.lcm_url));
    } catch (const std::runtime_error& e) {
      throw UsageError(std::string("--lcm-url: ") + e.what());
    }
  }
  return outputs;
}

/// The buffers of one frame in flight (ordered_pipeline's slot): re-used by the frame
/// `in_flight` later, so a run allocates them only `in_flight` times.
struct FrameSlot {
  RenderedImage image;                      ///< The primary camera's rendering (its colour).
  std::vector<std::uint16_t> depth_mm;      ///< The primary camera's noisy depth.
  RenderedImage rig_image;                  ///< Scratch for the rig's extra cameras.
  std::vector<std::uint16_t> rig_depth_mm;  ///< Scratch for the rig's extra cameras.
  std::vector<EncodedMessage> messages;     ///< In writing order: frame, VO, truth, rig frames.
  double render_seconds = 0.0;              ///< Render + noise of the primary camera.
};

/// The rig's frames after primary frame k (sensor_rig.hpp), encoded into slot.messages: each
/// extra camera at its time, from the body interpolated there; none after the last frame or
/// across a kidnap.
void encode_rig_frames(const SimOptions& o, const Trajectory& trajectory, int k,
                       const DepthRenderer& renderer, const KinectNoise& noise, FrameSlot& slot) {
  const auto next = static_cast<std::size_t>(k) + 1;
  if (o.rig.extra.empty()) return;
  const bool kidnap_next =
      std::any_of(trajectory.kidnaps.begin(), trajectory.kidnaps.end(),
                  [&](const KidnapEvent& e) { return static_cast<std::size_t>(e.frame) == next; });
  if (!o.rig.synchronised && (next >= trajectory.utimes.size() || kidnap_next)) return;
  const std::int64_t utime = trajectory.utimes[static_cast<std::size_t>(k)];
  const std::int64_t period_us =
      next < trajectory.utimes.size() ? trajectory.utimes[next] - utime : 0;
  RenderedImage& image = slot.rig_image;
  std::vector<std::uint16_t>& depth_mm = slot.rig_depth_mm;
  depth_mm.resize(static_cast<std::size_t>(o.camera.intrinsics.width) * o.camera.intrinsics.height);
  for (std::size_t j = 0; j < o.rig.extra.size(); ++j) {
    const std::int64_t t = rig_frame_utime(o.rig, j, utime, period_us);
    const Pose3d& body = trajectory.T_map_body[static_cast<std::size_t>(k)];
    const Pose3d T_map_body =
        t == utime ? body
                   : service::interpolate_pose(body, trajectory.T_map_body[next],
                                               static_cast<double>(t - utime) / period_us);
    renderer.render(T_map_body * o.rig.extra[j].T_body_cam, image);
    // Its own noise stream: frame k of camera j + 1.
    noise.apply(image.depth_m.data(), image.incidence_cos.data(), image.width, image.height,
                static_cast<std::uint64_t>(k) + ((static_cast<std::uint64_t>(j) + 1) << 32),
                depth_mm.data());
    const std::uint8_t* rgb = o.camera.rgb ? image.rgb.data() : nullptr;
    slot.messages.push_back({o.rig.extra[j].channel, t,
                             encode_message(service::encode_kinect_frame(
                                 t, image.width, image.height, depth_mm.data(), rgb))});
  }
}

/// Frames in flight at once: enough for every thread to work on its own frame while the
/// in-order writer waits for the oldest, and one more being written. TBB runs no more threads
/// than the machine has, so more slots than that would only hold memory (≈ 6 MB each at 640×480).
std::size_t frames_in_flight(int threads) {
  const int workers = threads > 0 ? std::min(threads, hardware_threads()) : hardware_threads();
  return 2 * static_cast<std::size_t>(std::max(workers, 1)) + 1;
}

/// Median and maximum of how late (ms) the live frames went out after their stamps.
struct Lateness {
  double median_ms = 0.0;
  double max_ms = 0.0;
};

Lateness summarise_lateness(std::vector<double> late_ms) {
  if (late_ms.empty()) return {};
  const auto middle = late_ms.begin() + static_cast<std::ptrdiff_t>(late_ms.size() / 2);
  std::nth_element(late_ms.begin(), middle, late_ms.end());
  return {*middle, *std::max_element(late_ms.begin(), late_ms.end())};
}

}  // namespace

void run_simulation(const SimOptions& o) {
  const ThreadLimit thread_limit(o.threads);
  const std::unique_ptr<Map> map = load_map(o.map);
  const Trajectory trajectory =
      o.trajectory_path.empty() ? generated_trajectory(o, *map) : trajectory_from_tum(o);
  const int frames = static_cast<int>(trajectory.T_map_cam.size());
  if (frames == 0) throw std::runtime_error(o.trajectory_path + ": no poses to render");

  // The world: the map itself, or the map with furniture moved and obstacles added.
  const World world = build_world(*map, path_pieces(trajectory), o.world);
  std::unique_ptr<Map> world_map;
  if (changes_world(o.world)) world_map = std::make_unique<Map>(world.mesh);
  const Map& rendered = world_map ? *world_map : *map;
  if (!o.output.world_out.empty()) write_ply(world.mesh, o.output.world_out);
  const std::vector<VoBurst> bursts = schedule_vo_bursts(o.vo.bursts, trajectory.utimes.front(),
                                                         trajectory.utimes.back(), o.vo.seed);

  const OutputOptions& out = o.output;
  std::vector<std::unique_ptr<LcmOutput>> lcm_outputs = open_lcm_outputs(out);
  std::unique_ptr<TumDatasetWriter> tum;
  if (!out.tum_dir.empty())
    tum = std::make_unique<TumDatasetWriter>(out.tum_dir, o.camera.intrinsics, o.camera.rgb);
  if (!out.cloud_dir.empty()) {
    std::error_code error;
    fs::create_directories(out.cloud_dir, error);
    if (error) throw std::runtime_error(out.cloud_dir + ": cannot create: " + error.message());
  }
  if (!o.rig.config_out.empty()) {
    std::ofstream rig_config(o.rig.config_out);
    rig_config << rig_config_yaml(o.rig, out.channel_frame, o.platform.T_body_cam,
                                  o.camera.intrinsics);
    if (!rig_config.flush()) throw std::runtime_error(o.rig.config_out + ": cannot write");
  }
  if (!out.gt_tum.empty()) check_writable(out.gt_tum);
  if (!out.info_json.empty()) check_writable(out.info_json);

  DepthRendererOptions render_options;
  render_options.max_range = kRenderRange;
  render_options.normals = false;
  render_options.colors = o.camera.rgb;
  render_options.texture = o.camera.texture;
  const DepthRenderer renderer(rendered, o.camera.intrinsics, render_options);
  const KinectNoise noise(o.camera.noise);
  const VoSimulator vo(o.vo, bursts);
  const std::vector<bot_core::pose_t> ground_truth =
      ground_truth_messages(trajectory.utimes, trajectory.T_map_body);
  const std::vector<WheelPose> wheel =
      o.wheel.channel.empty() ? std::vector<WheelPose>{}
                              : simulate_wheel_odometry(o.wheel, trajectory, o.platform.T_body_cam);
  std::size_t wheel_next = 0;  // the next wheel pose to write, in time order with the frames
  const auto wheel_until = [&](std::int64_t until_utime, std::vector<EncodedMessage>& batch) {
    for (; wheel_next < wheel.size() && wheel[wheel_next].msg.utime <= until_utime; ++wheel_next)
      batch.push_back(
          {o.wheel.channel, wheel[wheel_next].msg.utime, encode_message(wheel[wheel_next].msg)});
  };

  // Frames overlap (ordered_pipeline.hpp): rendering, noise, texture and encoding of several
  // frames run at once on the worker threads; the in-order stage writes the TUM folder and
  // clouds and hands the messages, in frame order, to the writer thread, which writes the log
  // and publishes (live: at the frames' times). The output is the plain loop's whatever the
  // thread count.
  const std::size_t in_flight = frames_in_flight(o.threads);
  std::vector<FrameSlot> slots(in_flight);
  const std::size_t pixels =
      static_cast<std::size_t>(o.camera.intrinsics.width) * o.camera.intrinsics.height;
  tools::ProgressBar progress("raymcl-sim", static_cast<std::uint64_t>(frames), !o.quiet);
  double simulate_seconds = 0.0;
  // Holds back the pipeline once in_flight frames wait to be written or are not yet due.
  std::unique_ptr<PacedWriter> writer;
  if (!lcm_outputs.empty())
    writer = std::make_unique<PacedWriter>(lcm_outputs, out.publish, in_flight);
  const auto wall_start = std::chrono::steady_clock::now();
  const auto work = [&](std::size_t frame, std::size_t slot_index) {
    const int k = static_cast<int>(frame);
    FrameSlot& slot = slots[slot_index];
    const std::int64_t utime = trajectory.utimes[k];
    const auto t0 = std::chrono::steady_clock::now();
    slot.depth_mm.resize(pixels);
    renderer.render(trajectory.T_map_cam[k], slot.image);
    noise.apply(slot.image.depth_m.data(), slot.image.incidence_cos.data(), slot.image.width,
                slot.image.height, static_cast<std::uint64_t>(k), slot.depth_mm.data());
    slot.render_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    slot.messages.clear();
    if (lcm_outputs.empty()) return;
    const std::uint8_t* rgb = o.camera.rgb ? slot.image.rgb.data() : nullptr;
    slot.messages.push_back(
        {out.channel_frame, utime,
         encode_message(service::encode_kinect_frame(utime, slot.image.width, slot.image.height,
                                                     slot.depth_mm.data(), rgb))});
    if (k > 0) {
      // After its frame, as a live VO publishes it.
      const auto update = vo.update(static_cast<std::uint64_t>(k), trajectory.utimes[k - 1], utime,
                                    seen_camera_motion(trajectory, static_cast<std::size_t>(k)));
      if (update) slot.messages.push_back({out.channel_vo, utime, encode_message(*update)});
    }
    slot.messages.push_back({out.channel_gt, utime, encode_message(ground_truth[k])});
    encode_rig_frames(o, trajectory, k, renderer, noise, slot);
  };
  const auto finish = [&](std::size_t frame, std::size_t slot_index) {
    const int k = static_cast<int>(frame);
    FrameSlot& slot = slots[slot_index];
    const std::int64_t utime = trajectory.utimes[k];
    simulate_seconds += slot.render_seconds;
    if (writer) {
      // The estimator's poses up to the frame's time come before it, and after the last frame
      // the poses that bracket it.
      std::vector<EncodedMessage> batch;
      wheel_until(utime, batch);
      for (EncodedMessage& m : slot.messages) batch.push_back(std::move(m));
      if (k + 1 == frames) wheel_until(INT64_MAX, batch);
      writer->push(utime - trajectory.utimes.front(), std::move(batch));
    }
    const std::uint8_t* rgb = o.camera.rgb ? slot.image.rgb.data() : nullptr;
    if (tum) tum->write(utime, slot.depth_mm.data(), rgb, trajectory.T_map_cam[k]);
    if (!out.cloud_dir.empty())
      write_pcd(out.cloud_dir + "/" + TumDatasetWriter::stamp(utime) + ".pcd", o.camera.intrinsics,
                slot.depth_mm.data(), rgb);
    progress.update(static_cast<std::uint64_t>(k + 1));
  };
  ordered_pipeline(static_cast<std::size_t>(frames), in_flight, work, finish);
  if (writer) writer->finish();
  progress.finish();
  const double wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  if (!out.gt_tum.empty()) {
    std::vector<service::StampedPose> poses;
    for (int k = 0; k < frames; ++k)
      poses.push_back({trajectory.utimes[k], trajectory.T_map_cam[k]});
    service::write_tum(out.gt_tum, poses);
  }
  if (!out.info_json.empty()) {
    std::ofstream info(out.info_json);
    write_run_info(info, o, trajectory, bursts, world);
    if (!info.flush()) throw std::runtime_error(out.info_json + ": cannot write");
  }
  if (!o.quiet) {
    for (const KidnapEvent& e : trajectory.kidnaps)
      std::printf("raymcl-sim: %s\n", describe_kidnap(e).c_str());
    if (changes_world(o.world))
      std::printf(
          "raymcl-sim: world = map + %zu objects (%d people, %d furniture asked), %zu boxes "
          "removed, %zu left in place\n",
          world.added.size(), world.clutter_requested, world.furniture_requested,
          world.removed.size(), world.kept.size());
    if (!wheel.empty()) {
      const auto slips =
          std::count_if(wheel.begin(), wheel.end(), [](const WheelPose& w) { return w.slipped; });
      std::printf("raymcl-sim: %zu wheel odometry poses on %s at %g Hz, %ld slips\n", wheel.size(),
                  o.wheel.channel.c_str(), o.wheel.rate_hz, static_cast<long>(slips));
    }
    const double ms = 1e3 * simulate_seconds / frames;
    std::printf(
        "raymcl-sim: %d frames %dx%d, %.1f m of trajectory; %.1f frames/s end to end (render + "
        "noise %.2f ms/frame, %d threads, %zu frames in flight)\n",
        frames, o.camera.intrinsics.width, o.camera.intrinsics.height, trajectory.length_m,
        frames / wall_seconds, ms, o.threads > 0 ? o.threads : hardware_threads(), in_flight);
    if (out.publish && writer) {
      const Lateness late = summarise_lateness(writer->late_ms());
      std::printf(
          "raymcl-sim: published at the frame stamps, late by %.2f ms median, %.2f ms max\n",
          late.median_ms, late.max_ms);
    }
  }
}

}  // namespace raymcl::sim
