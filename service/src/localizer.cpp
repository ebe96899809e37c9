#include "raymcl/service/localizer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "fovis/update_t.hpp"
#include "raymcl/init_t.hpp"
#include "raymcl/service/tum_trajectory.hpp"

namespace raymcl::service {
namespace {
// Bounds on RAYMCL_INIT fields (metres, radians): generous for any building, small enough that
// every particle stays a valid float ray origin for Embree.
constexpr double kMaxInitCoordinate = 1e5;
constexpr double kMaxInitHeight = 1e3;
constexpr double kMaxInitSigmaM = 1e3;
constexpr double kMaxInitSigmaRad = 10.0;

// Frames missing from the input: an interval longer than kGapFactor median intervals is a gap
// of round(interval / median) − 1 frames, once kGapMinIntervals intervals give the median
// (a camera's timestamps jitter by a small fraction of its period). An interval longer than
// kGapMaxS is a pause of the camera, not a loss.
constexpr double kGapFactor = 1.5;
constexpr std::size_t kGapMinIntervals = 8;
constexpr double kGapMaxS = 2.0;

std::string seconds_text(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g s", s);
  return buf;
}
}  // namespace

/// The accumulator of a rig: with several cameras, frames fall inside the VO's intervals (VO
/// runs on camera 0's frames), so deltas are interpolated there (docs/filter.md "Several
/// cameras").
namespace {
OdometryAccumulatorConfig rig_odometry(const LocalizerConfig& config) {
  OdometryAccumulatorConfig odometry = config.odometry;
  if (config.cameras.size() > 1) odometry.interpolate_within_updates = true;
  return odometry;
}
}  // namespace

Localizer::Localizer(const LocalizerConfig& config)
    : config_(config),
      odometry_(effective_odometry_inputs(config.odometry_inputs, config.channels.odometry),
                rig_odometry(config)) {
  if (config_.map_file.empty()) throw std::runtime_error("no map given (--map or map.file)");
  map_ = std::make_unique<Map>(load_mesh(config_.map_file, config_.mesh));
  free_space_ = std::make_unique<FreeSpace>(*map_, localizer_free_space_options(config_));
  FilterConfig filter_config = config_.filter;
  filter_config.global_prior = {config_.init.height_min, config_.init.height_max};
  cameras_ = rig_cameras(config_);
  // Camera 0 is what the single-camera keys mean elsewhere (the init pose's camera frame).
  config_.intrinsics = cameras_.front().intrinsics;
  config_.T_body_cam = cameras_.front().T_body_cam;
  std::vector<CameraSensorParams> sensors;
  for (const CameraConfig& camera : cameras_) {
    sensors.push_back({camera.intrinsics, camera.decimation, camera.T_body_cam});
    decimators_.push_back(std::make_unique<DecimatedCamera>(camera.intrinsics, camera.decimation));
  }
  last_camera_frame_utime_.resize(cameras_.size());
  camera_input_.resize(cameras_.size());
  filter_ = std::make_unique<ParticleFilter>(*map_, free_space_.get(), sensors, filter_config);
  initialize_from_config();
}

Localizer::~Localizer() = default;

void Localizer::note(const std::string& text) const {
  if (note_sink_) note_sink_(text);
}

void Localizer::reset_stream() {
  last_frame_utime_.reset();
  std::fill(last_camera_frame_utime_.begin(), last_camera_frame_utime_.end(), std::nullopt);
  odometry_.reset();
}

void Localizer::initialize_from_config() {
  const InitConfig& init = config_.init;
  switch (init.mode) {
    case InitMode::kNone:
      return;
    case InitMode::kPose: {
      // The init pose is the camera's optical frame; the filter's state is the body.
      const Pose3d T_map_cam =
          init.tum_file.empty() ? init.T_map_cam : read_tum(init.tum_file).front().T_map_cam;
      filter_->init_gaussian(T_map_cam * config_.T_body_cam.inverse(), init.sigma);
      break;
    }
    case InitMode::kGlobal:
      if (free_space_->empty())
        throw std::runtime_error(config_.map_file +
                                 ": no free space found for global initialisation");
      filter_->init_global(init.height_min, init.height_max);
      break;
  }
  reset_stream();
}

void Localizer::initialize_at(const Pose3d& T_map_body, const Vector6d& sigma) {
  filter_->init_gaussian(T_map_body, sigma);
  reset_stream();
}

// ---- Bookkeeping.

void Localizer::refuse(const std::string& channel, const Rejection& why, std::int64_t n) {
  if (n <= 0 || why.reason == Reason::kNone) return;
  const ReasonInfo& row = info(why.reason);
  const bool wire = row.layer == Layer::kWire;
  if (wire) stats_.messages_undecodable += n;
  switch (odometry_.index(channel) >= 0 ? InputKind::kOdometry : input_kind(config_, channel)) {
    case InputKind::kFrame:
      if (row.frame_outcome == FrameOutcome::kDropped) {
        stats_.frames_received += n;
        stats_.frames_dropped += n;
      } else if (!wire) {
        stats_.frames_received += n;
        stats_.frames_rejected += n;
      }
      break;
    case InputKind::kOdometry:
      if (!wire) stats_.odometry_received += n;
      stats_.odometry_rejected += n;
      break;
    case InputKind::kInit:
      if (!wire) stats_.init_received += n;
      stats_.init_rejected += n;
      break;
    case InputKind::kOther:
      break;
  }
  count(why, n);
}

void Localizer::count(const Rejection& why, std::int64_t n) {
  stats_.reasons.add(why.reason, n);
  const std::string text = why.text();
  stats_.last_message[static_cast<std::size_t>(why.reason)] = text;
  if (info(why.reason).error) stats_.last_error = text;
}

void Localizer::count_input_frame(std::optional<std::int64_t> frame_utime,
                                  std::optional<int> camera) {
  ++stats_.frames_received;
  if (!frame_utime) return;
  // Several cameras interleave at any phase: the gaps are each camera's (a camera whose frames
  // are known), the period (the daemon's step budget) is the whole input's.
  const bool rig = cameras_.size() > 1;
  if (rig && camera && *camera >= 0 && *camera < static_cast<int>(camera_input_.size())) {
    CameraInput& input = camera_input_[static_cast<std::size_t>(*camera)];
    add_interval(input.last_utime, input.period, *frame_utime, true);
  }
  add_interval(last_input_frame_utime_, stats_.frame_period_ms, *frame_utime, !rig);
}

void Localizer::add_interval(std::optional<std::int64_t>& last_utime, RecentSamples& period,
                             std::int64_t frame_utime, bool count_gaps) {
  if (last_utime && frame_utime > *last_utime) {
    const double interval_ms = static_cast<double>(frame_utime - *last_utime) * 1e-3;
    if (count_gaps && period.size() >= kGapMinIntervals) {
      const double median = period.median();
      if (median > 0.0 && interval_ms > kGapFactor * median && interval_ms <= kGapMaxS * 1e3)
        stats_.reasons.add(Reason::kInputGap,
                           static_cast<std::int64_t>(std::lround(interval_ms / median)) - 1);
    }
    period.add(interval_ms);
  }
  if (!last_utime || frame_utime > *last_utime) last_utime = frame_utime;
}

void Localizer::drop_frame(Reason why, std::optional<std::int64_t> frame_utime,
                           const std::string& message, std::int64_t n, std::optional<int> camera) {
  if (n <= 0) return;
  for (std::int64_t i = 0; i < n; ++i)
    count_input_frame(i == 0 ? frame_utime : std::nullopt, camera);
  stats_.frames_dropped += n;
  count({why, message}, n);
}

void Localizer::saw_input(std::int64_t clock_utime) {
  if (!first_clock_utime_) first_clock_utime_ = clock_utime;
}

// ---- Inputs.

std::optional<DepthImage> Localizer::accept(const std::string& channel, BusInput&& input,
                                            std::int64_t clock_utime) {
  saw_input(clock_utime);
  if (auto* image = std::get_if<DepthImage>(&input)) {
    // Attributed by its channel, whoever decoded it.
    if (const auto camera = frame_camera(config_, channel)) image->camera = *camera;
    if (auto problem = frame_problem(*image, channel)) {
      refuse(channel, *problem);
      return std::nullopt;
    }
    if (!odometry_absent_noted_ && odometry_absent(clock_utime)) {
      odometry_absent_noted_ = true;
      note(std::string("no ") + odometry_word() + " on " + odometry_.primary_channel() + " for " +
           seconds_text(config_.publish.odometry_absent_s) +
           " (lcm.odometry_absent_s): frames are processed without waiting for it, "
           "predicted at constant velocity");
    }
    return std::move(*image);
  }
  if (auto* vo = std::get_if<fovis::update_t>(&input)) {
    accept_odometry(channel, *vo, clock_utime);
  } else if (auto* pose = std::get_if<bot_core::pose_t>(&input)) {
    accept_pose_odometry(channel, *pose, clock_utime);
  } else if (auto* init = std::get_if<raymcl::init_t>(&input)) {
    accept_init(*init);
  } else if (auto* why = std::get_if<Rejection>(&input)) {
    refuse(channel, *why);
  }
  return std::nullopt;
}

const char* Localizer::odometry_word() const {
  return odometry_.config(0).type == OdometryType::kFovis ? "VO" : "odometry";
}

void Localizer::heard_odometry(std::int64_t clock_utime) {
  saw_input(clock_utime);
  last_odometry_clock_utime_ = clock_utime;
  if (odometry_absent_noted_) {
    odometry_absent_noted_ = false;
    note(odometry_word() + (" on " + odometry_.primary_channel()) + " again: frames wait up to " +
         seconds_text(config_.publish.odometry_wait_s) + " for it (lcm.odometry_wait_s)");
  }
  ++stats_.odometry_received;
}

void Localizer::accept_odometry(const fovis::update_t& msg, std::int64_t clock_utime) {
  accept_odometry(odometry_.primary_channel(), msg, clock_utime);
}

void Localizer::accept_odometry(const std::string& channel, const fovis::update_t& msg,
                                std::int64_t clock_utime) {
  const int i = odometry_.index(channel);
  if (i < 0) return;  // not an odometry input (the decoder does not decode such channels)
  heard_odometry(clock_utime);
  Rejection why;
  if (odometry_.add(static_cast<std::size_t>(i), msg, &why) == OdometryAddResult::kRejected) {
    ++stats_.odometry_rejected;
    if (why.message.empty()) why.message = channel + ": " + why.text();
    count(why);
  }
}

void Localizer::accept_pose_odometry(const std::string& channel, const bot_core::pose_t& msg,
                                     std::int64_t clock_utime) {
  const int i = odometry_.index(channel);
  if (i < 0) return;  // not an odometry input (the decoder does not decode such channels)
  heard_odometry(clock_utime);
  Rejection why;
  const PoseAddResult result = odometry_.add(static_cast<std::size_t>(i), msg, &why);
  if (result != PoseAddResult::kAccepted) {
    // A jump is kept as a new origin, but its step is refused like an implausible VO delta.
    ++stats_.odometry_rejected;
    why.message = channel + ": " + why.text();
    count(why);
  }
}

bool Localizer::accept_init(const raymcl::init_t& msg) {
  ++stats_.init_received;
  const auto reject = [&](const std::string& what) {
    ++stats_.init_rejected;
    count({Reason::kBadInit, config_.channels.init + ": " + what});
    return false;
  };
  // A message field sizes the particle set: capped by the configured counts, so that one
  // RAYMCL_INIT cannot make every later step cost seconds (found by tests/fuzz/fuzz_bus_pipeline:
  // 10^6 particles were accepted).
  const FilterConfig& fc = config_.filter;
  const int max_particles =
      std::max({fc.resampling.kld.n_max, fc.global_particles, fc.initial_particles});
  if (msg.particles < 0 || msg.particles > max_particles)
    return reject("particles " + std::to_string(msg.particles) + " not in [0, " +
                  std::to_string(max_particles) + "] (filter.global_particles, kld.n_max)");
  if (msg.mode == raymcl::init_t::GLOBAL) {
    double h_min = msg.height_min, h_max = msg.height_max;
    if (h_min == 0.0 && h_max == 0.0) {
      h_min = config_.init.height_min;
      h_max = config_.init.height_max;
    }
    // Finite is not enough: a height of 1e300 m becomes an infinite float ray origin, on which
    // Embree asserts (found by tests/fuzz/fuzz_bus_pipeline).
    if (!std::isfinite(h_min) || !std::isfinite(h_max) || h_min > h_max || h_min < 0.0 ||
        h_max > kMaxInitHeight)
      return reject("height_min/height_max invalid (need 0 <= min <= max <= " +
                    std::to_string(kMaxInitHeight) + " m)");
    if (free_space_->empty()) return reject("map has no free space for global init");
    filter_->init_global(h_min, h_max, msg.particles);
    note(config_.channels.init + ": global initialisation, " +
         std::to_string(filter_->particles().size()) + " particles");
  } else if (msg.mode == raymcl::init_t::POSE) {
    const Eigen::Vector3d p(msg.pos[0], msg.pos[1], msg.pos[2]);
    const Eigen::Quaterniond q(msg.orientation[0], msg.orientation[1], msg.orientation[2],
                               msg.orientation[3]);
    // Bounded, not only finite: huge values overflow the float rays or the quaternion norm
    // (found by tests/fuzz/fuzz_bus_pipeline).
    if (!p.allFinite() || !q.coeffs().allFinite() ||
        !(p.cwiseAbs().maxCoeff() <= kMaxInitCoordinate) ||
        !(q.coeffs().cwiseAbs().maxCoeff() <= 1e6) || q.norm() < 1e-6)
      return reject("pos/orientation not finite, beyond " + std::to_string(kMaxInitCoordinate) +
                    " m, or a zero quaternion");
    Vector6d sigma;
    for (int i = 0; i < 6; ++i) {
      const double cap = i < 3 ? kMaxInitSigmaM : kMaxInitSigmaRad;
      if (!std::isfinite(msg.sigma[i]) || msg.sigma[i] < 0.0 || msg.sigma[i] > cap)
        return reject("sigma[" + std::to_string(i) +
                      "] invalid (need 0 <= sigma <= " + std::to_string(cap) + ")");
      sigma[i] = msg.sigma[i] > 0.0 ? msg.sigma[i] : config_.init.sigma[i];
    }
    if (msg.pose_frame != raymcl::init_t::FRAME_CAMERA &&
        msg.pose_frame != raymcl::init_t::FRAME_BODY)
      return reject("unknown pose_frame " + std::to_string(msg.pose_frame));
    const Pose3d T = make_pose(p, q);
    filter_->init_gaussian(
        msg.pose_frame == raymcl::init_t::FRAME_BODY ? T : T * config_.T_body_cam.inverse(), sigma,
        msg.particles);
    note(config_.channels.init + ": initialised at a pose, " +
         std::to_string(filter_->particles().size()) + " particles");
  } else {
    return reject("unknown mode " + std::to_string(msg.mode));
  }
  reset_stream();
  return true;
}

// ---- Scheduling.

std::optional<Rejection> Localizer::frame_problem(const DepthImage& image,
                                                  std::string_view channel) const {
  if (image.camera < 0 || image.camera >= static_cast<int>(cameras_.size()))
    return Rejection{Reason::kInternal, std::string(channel) + ": frame of camera " +
                                            std::to_string(image.camera) + ", the rig has " +
                                            std::to_string(cameras_.size())};
  const CameraConfig& camera = cameras_[static_cast<std::size_t>(image.camera)];
  const FrameSizeRule rule = FrameSizeRule::of(camera.intrinsics, camera.decimation);
  if (auto problem = rule.check(image.width, image.height, channel)) return problem;
  if (image.width < 1 || image.height < 1 ||
      image.depth_mm.size() != static_cast<std::size_t>(image.width) * image.height)
    return Rejection{Reason::kBadSize, std::string(channel) + ": depth frame of " +
                                           std::to_string(image.width) + "x" +
                                           std::to_string(image.height) + " holds " +
                                           std::to_string(image.depth_mm.size()) + " pixels"};
  // A frame without a single return (a sensor glitch, a covered lens) carries no information;
  // skipped, so that it cannot displace a good frame or stand in for one.
  if (std::none_of(image.depth_mm.begin(), image.depth_mm.end(),
                   [](std::uint16_t d) { return d != 0; }))
    return Rejection{Reason::kNoValidDepth, std::string(channel) + ": depth frame at " +
                                                std::to_string(image.utime) +
                                                " us has no valid pixel"};
  return std::nullopt;
}

bool Localizer::odometry_ready(std::int64_t frame_utime) const {
  if (!last_frame_utime_) return true;
  return odometry_.ready(*last_frame_utime_, frame_utime);
}

bool Localizer::odometry_absent(std::int64_t clock_utime) const {
  const std::optional<std::int64_t>& since =
      last_odometry_clock_utime_ ? last_odometry_clock_utime_ : first_clock_utime_;
  if (!since) return false;
  const double quiet_s = static_cast<double>(clock_utime - *since) * 1e-6;
  return quiet_s >= config_.publish.odometry_absent_s;
}

std::optional<LocalizerOutput> Localizer::process_frame(const DepthImage& image) {
  // Frames from accept() passed this check; the check is for direct callers (tests, tools).
  const bool known_camera = image.camera >= 0 && image.camera < static_cast<int>(cameras_.size());
  const std::string& channel = known_camera
                                   ? cameras_[static_cast<std::size_t>(image.camera)].channel
                                   : config_.channels.kinect_frame;
  if (auto problem = frame_problem(image, channel)) {
    refuse(channel, *problem);
    return std::nullopt;
  }
  if (!filter_->initialized()) {
    drop_frame(Reason::kNotInitialized, image.utime,
               "no initial pose: give --init-pose, --init-tum or --init-global (init.mode), or "
               "send " +
                   config_.channels.init);
    return std::nullopt;
  }
  const std::size_t cam = static_cast<std::size_t>(image.camera);
  const std::optional<std::int64_t>& last_of_camera = last_camera_frame_utime_[cam];
  // A frame of another camera at the same time (a synchronised rig) is no duplicate.
  const bool same_time_other_camera = last_frame_utime_ && image.utime == *last_frame_utime_ &&
                                      (!last_of_camera || *last_of_camera != image.utime);
  if (last_frame_utime_ && image.utime <= *last_frame_utime_ && !same_time_other_camera) {
    refuse(channel,
           {image.utime == *last_frame_utime_ ? Reason::kDuplicateFrame : Reason::kTimeBackwards,
            "depth frame at " + std::to_string(image.utime) + " us is not after " +
                std::to_string(*last_frame_utime_) + " us"});
    return std::nullopt;
  }
  std::unique_ptr<DecimatedCamera>& decimator = decimators_[cam];
  const CameraConfig& rig_camera = cameras_[cam];
  if (image.width != decimator->full().width || image.height != decimator->full().height) {
    // Another resolution of the configured camera (FrameSizeRule): the decimated rays are the
    // same, only the full-resolution pixels each one takes change.
    const Intrinsics k = intrinsics_for_frame(rig_camera.intrinsics, image.width, image.height);
    decimator = std::make_unique<DecimatedCamera>(k, rig_camera.decimation);
    char text[160];
    std::snprintf(
        text, sizeof text,
        "depth frames are %dx%d: intrinsics %dx%d scaled to fx %.2f fy %.2f cx %.2f cy %.2f",
        k.width, k.height, rig_camera.intrinsics.width, rig_camera.intrinsics.height, k.fx, k.fy,
        k.cx, k.cy);
    note(cameras_.size() > 1 ? rig_camera.channel + ": " + text : std::string(text));
  }

  decimator->decimate(image.depth_mm.data(), config_.filter.likelihood.d_min,
                      config_.filter.likelihood.d_max, measured_depth_m_);
  if (same_time_other_camera) {
    // No time has passed: the same state, weighed by another camera.
  } else if (last_frame_utime_) {
    const double dt = static_cast<double>(image.utime - *last_frame_utime_) * 1e-6;
    // The first odometry input with a delta, as a body delta (docs/filter.md §3, eq. 3.3); VO
    // measures camera 0's motion (docs/frames.md, §11).
    odometry_used_ =
        odometry_.take(*last_frame_utime_, image.utime, filter_->sensor(0).T_body_cam());
    filter_->predict(odometry_used_.body_delta, dt);
  } else {
    odometry_.consume(image.utime);
    odometry_used_ = {};
  }
  LocalizerOutput out;
  out.estimate = filter_->update(measured_depth_m_, image.camera);
  out.timings = filter_->timings();
  out.utime = image.utime;
  out.frame_index = frames_processed_++;
  out.T_map_body = out.estimate.pose.T_map_body;
  const PoseEstimate camera = attached_estimate(out.estimate.pose, filter_->sensor(0).T_body_cam());
  out.T_map_cam = camera.T_map_body;
  out.camera_covariance = camera.covariance;
  out.particle_ceiling = filter_->particle_ceiling();
  stats_.step_ms.add(out.timings.total_ms());
  if (out.estimate.odometry_rejected) {
    ++stats_.odometry_rejected;
    const std::string& from =
        odometry_.config(static_cast<std::size_t>(std::max(odometry_used_.input, 0))).channel;
    count({Reason::kImplausibleJump,
           from + ": odometry delta beyond max_speed/max_turn_rate ignored"});
  }
  last_frame_utime_ = image.utime;
  last_camera_frame_utime_[cam] = image.utime;
  count_input_frame(image.utime, image.camera);
  ++stats_.frames_processed;
  return out;
}

}  // namespace raymcl::service
