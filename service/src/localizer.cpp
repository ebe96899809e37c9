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

Localizer::Localizer(const LocalizerConfig& config)
    : config_(config),
      odometry_(effective_odometry_inputs(config.odometry_inputs, config.channels.odometry),
                config.odometry) {
  if (config_.map_file.empty()) throw std::runtime_error("no map given (--map or map.file)");
  map_ = std::make_unique<Map>(load_mesh(config_.map_file, config_.mesh));
  free_space_ = std::make_unique<FreeSpace>(*map_, localizer_free_space_options(config_));
  FilterConfig filter_config = config_.filter;
  filter_config.global_prior = {config_.init.height_min, config_.init.height_max};
  const CameraSensorParams camera{config_.intrinsics, config_.decimation, config_.T_body_cam};
  filter_ = std::make_unique<ParticleFilter>(
      *map_, free_space_.get(), std::vector<CameraSensorParams>{camera}, filter_config);
  decimator_ = std::make_unique<DecimatedCamera>(config_.intrinsics, config_.decimation);
  initialize_from_config();
}

Localizer::~Localizer() = default;

void Localizer::note(const std::string& text) const {
  if (note_sink_) note_sink_(text);
}

void Localizer::reset_stream() {
  last_frame_utime_.reset();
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
  switch (odometry_.index(channel) >= 0 ? InputKind::kOdometry
                                        : input_kind(config_.channels, channel)) {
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

void Localizer::count_input_frame(std::optional<std::int64_t> frame_utime) {
  ++stats_.frames_received;
  if (!frame_utime) return;
  if (last_input_frame_utime_ && *frame_utime > *last_input_frame_utime_) {
    const double interval_ms = static_cast<double>(*frame_utime - *last_input_frame_utime_) * 1e-3;
    RecentSamples& period = stats_.frame_period_ms;
    if (period.size() >= kGapMinIntervals) {
      const double median = period.median();
      if (median > 0.0 && interval_ms > kGapFactor * median && interval_ms <= kGapMaxS * 1e3)
        stats_.reasons.add(Reason::kInputGap,
                           static_cast<std::int64_t>(std::lround(interval_ms / median)) - 1);
    }
    period.add(interval_ms);
  }
  if (!last_input_frame_utime_ || *frame_utime > *last_input_frame_utime_)
    last_input_frame_utime_ = frame_utime;
}

void Localizer::drop_frame(Reason why, std::optional<std::int64_t> frame_utime,
                           const std::string& message, std::int64_t n) {
  if (n <= 0) return;
  for (std::int64_t i = 0; i < n; ++i) count_input_frame(i == 0 ? frame_utime : std::nullopt);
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
  const FrameSizeRule rule = FrameSizeRule::of(config_.intrinsics, config_.decimation);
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
  const std::string& channel = config_.channels.kinect_frame;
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
  if (last_frame_utime_ && image.utime <= *last_frame_utime_) {
    refuse(channel,
           {image.utime == *last_frame_utime_ ? Reason::kDuplicateFrame : Reason::kTimeBackwards,
            "depth frame at " + std::to_string(image.utime) + " us is not after " +
                std::to_string(*last_frame_utime_) + " us"});
    return std::nullopt;
  }
  if (image.width != decimator_->full().width || image.height != decimator_->full().height) {
    // Another resolution of the configured camera (FrameSizeRule): the decimated rays are the
    // same, only the full-resolution pixels each one takes change.
    const Intrinsics k = intrinsics_for_frame(config_.intrinsics, image.width, image.height);
    decimator_ = std::make_unique<DecimatedCamera>(k, config_.decimation);
    char text[160];
    std::snprintf(
        text, sizeof text,
        "depth frames are %dx%d: intrinsics %dx%d scaled to fx %.2f fy %.2f cx %.2f cy %.2f",
        k.width, k.height, config_.intrinsics.width, config_.intrinsics.height, k.fx, k.fy, k.cx,
        k.cy);
    note(text);
  }

  decimator_->decimate(image.depth_mm.data(), config_.filter.likelihood.d_min,
                       config_.filter.likelihood.d_max, measured_depth_m_);
  if (last_frame_utime_) {
    const double dt = static_cast<double>(image.utime - *last_frame_utime_) * 1e-6;
    // The first odometry input with a delta, as a body delta (docs/filter.md §3, eq. 3.3).
    odometry_used_ = odometry_.take(*last_frame_utime_, image.utime, config_.T_body_cam);
    filter_->predict(odometry_used_.body_delta, dt);
  } else {
    odometry_.consume(image.utime);
    odometry_used_ = {};
  }
  LocalizerOutput out;
  out.estimate = filter_->update(measured_depth_m_);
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
  count_input_frame(image.utime);
  ++stats_.frames_processed;
  return out;
}

}  // namespace raymcl::service
