#include "raymcl/service/localizer.hpp"

#include <algorithm>
#include <cmath>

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
}  // namespace

void ServiceStats::reject(const Rejection& why) {
  reasons.add(why.reason);
  last_error = why.message.empty() ? why.reason : why.message;
}

Localizer::Localizer(const LocalizerConfig& config)
    : config_(config), odometry_(config.odometry) {
  if (config_.map_file.empty()) throw std::runtime_error("no map given (--map or map.file)");
  map_ = std::make_unique<Map>(load_mesh(config_.map_file, config_.mesh));
  free_space_ = std::make_unique<FreeSpace>(*map_, localizer_free_space_options(config_));
  FilterConfig filter_config = config_.filter;
  filter_config.global_prior = {config_.init.height_min, config_.init.height_max};
  const CameraSensorParams camera{config_.intrinsics, config_.decimation, config_.T_body_cam};
  filter_ = std::make_unique<ParticleFilter>(*map_, free_space_.get(),
                                             std::vector<CameraSensorParams>{camera}, filter_config);
  initialize_from_config();
}

Localizer::~Localizer() = default;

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
        throw std::runtime_error(config_.map_file + ": no free space found for global initialisation");
      filter_->init_global(init.height_min, init.height_max);
      break;
  }
  last_frame_utime_.reset();
  odometry_.reset();
}

void Localizer::add_odometry(const fovis::update_t& msg) {
  ++stats_.odometry_received;
  Rejection why;
  if (odometry_.add(msg, &why) == OdometryAddResult::kRejected) {
    ++stats_.odometry_rejected;
    if (why.message.empty()) why.message = config_.channels.odometry + ": " + why.reason;
    stats_.reject(why);
  }
}

bool Localizer::odometry_ready(std::int64_t utime) const {
  if (!last_frame_utime_) return true;
  return odometry_.compose(*last_frame_utime_, utime).has_value();
}

bool Localizer::handle_init(const raymcl::init_t& msg) {
  ++stats_.init_received;
  const auto reject = [&](const std::string& reason, const std::string& what) {
    ++stats_.init_rejected;
    stats_.reject({reason, config_.channels.init + ": " + what});
    return false;
  };
  // A message field sizes the particle set: capped by the configured counts, so that one
  // RAYMCL_INIT cannot make every later step cost seconds (found by tests/fuzz/fuzz_bus_pipeline:
  // 10^6 particles were accepted).
  const FilterConfig& fc = config_.filter;
  const int max_particles =
      std::max({fc.resampling.kld.n_max, fc.global_particles, fc.initial_particles});
  if (msg.particles < 0 || msg.particles > max_particles)
    return reject("bad_init", "particles " + std::to_string(msg.particles) + " not in [0, " +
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
      return reject("bad_init", "height_min/height_max invalid (need 0 <= min <= max <= " +
                                    std::to_string(kMaxInitHeight) + " m)");
    if (free_space_->empty()) return reject("bad_init", "map has no free space for global init");
    filter_->init_global(h_min, h_max, msg.particles);
  } else if (msg.mode == raymcl::init_t::POSE) {
    const Eigen::Vector3d p(msg.pos[0], msg.pos[1], msg.pos[2]);
    const Eigen::Quaterniond q(msg.orientation[0], msg.orientation[1], msg.orientation[2],
                               msg.orientation[3]);
    // Bounded, not only finite: huge values overflow the float rays or the quaternion norm
    // (found by tests/fuzz/fuzz_bus_pipeline).
    if (!p.allFinite() || !q.coeffs().allFinite() || !(p.cwiseAbs().maxCoeff() <= kMaxInitCoordinate) ||
        !(q.coeffs().cwiseAbs().maxCoeff() <= 1e6) || q.norm() < 1e-6)
      return reject("bad_init", "pos/orientation not finite, beyond " +
                                    std::to_string(kMaxInitCoordinate) + " m, or a zero quaternion");
    Vector6d sigma;
    for (int i = 0; i < 6; ++i) {
      const double cap = i < 3 ? kMaxInitSigmaM : kMaxInitSigmaRad;
      if (!std::isfinite(msg.sigma[i]) || msg.sigma[i] < 0.0 || msg.sigma[i] > cap)
        return reject("bad_init", "sigma[" + std::to_string(i) + "] invalid (need 0 <= sigma <= " +
                                      std::to_string(cap) + ")");
      sigma[i] = msg.sigma[i] > 0.0 ? msg.sigma[i] : config_.init.sigma[i];
    }
    if (msg.pose_frame != raymcl::init_t::FRAME_CAMERA && msg.pose_frame != raymcl::init_t::FRAME_BODY)
      return reject("bad_init", "unknown pose_frame " + std::to_string(msg.pose_frame));
    const Pose3d T = make_pose(p, q);
    filter_->init_gaussian(
        msg.pose_frame == raymcl::init_t::FRAME_BODY ? T : T * config_.T_body_cam.inverse(), sigma,
        msg.particles);
  } else {
    return reject("bad_init", "unknown mode " + std::to_string(msg.mode));
  }
  last_frame_utime_.reset();
  odometry_.reset();
  return true;
}

std::optional<Rejection> Localizer::frame_problem(const DepthImage& image) const {
  const Intrinsics& k = config_.intrinsics;
  if (image.width != k.width || image.height != k.height ||
      image.depth_mm.size() != static_cast<std::size_t>(k.width) * k.height)
    return Rejection{"wrong_size", "depth frame is " + std::to_string(image.width) + "x" +
                                       std::to_string(image.height) + ", intrinsics say " +
                                       std::to_string(k.width) + "x" + std::to_string(k.height)};
  // A frame without a single return (a sensor glitch, a covered lens) carries no information;
  // skipped, so that it cannot displace a good frame or stand in for one.
  if (std::none_of(image.depth_mm.begin(), image.depth_mm.end(), [](std::uint16_t d) { return d != 0; }))
    return Rejection{"no_valid_depth",
                     "depth frame at " + std::to_string(image.utime) + " us has no valid pixel"};
  return std::nullopt;
}

std::optional<LocalizerOutput> Localizer::process_frame(const DepthImage& image) {
  if (auto problem = frame_problem(image)) {
    ++stats_.frames_rejected;
    stats_.reject(*problem);
    return std::nullopt;
  }
  if (!filter_->initialized()) {
    ++stats_.frames_dropped;
    stats_.reasons.add("not_initialized");
    return std::nullopt;
  }
  if (last_frame_utime_ && image.utime <= *last_frame_utime_) {
    ++stats_.frames_rejected;
    stats_.reject({image.utime == *last_frame_utime_ ? "duplicate_frame" : "time_backwards",
                   "depth frame at " + std::to_string(image.utime) + " us is not after " +
                       std::to_string(*last_frame_utime_) + " us"});
    return std::nullopt;
  }

  filter_->sensor(0).camera().decimate(image.depth_mm.data(), config_.filter.likelihood.d_min,
                                       config_.filter.likelihood.d_max, measured_depth_m_);
  if (last_frame_utime_) {
    const double dt = static_cast<double>(image.utime - *last_frame_utime_) * 1e-6;
    // VO measures the camera's motion: the filter moves bodies (docs/frames.md).
    std::optional<Odometry> odometry = odometry_.take(*last_frame_utime_, image.utime);
    if (odometry) odometry = camera_to_body_odometry(*odometry, config_.T_body_cam);
    filter_->predict(odometry, dt);
  } else {
    odometry_.consume(image.utime);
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
  if (last_frame_utime_)
    stats_.frame_period_ms.add(static_cast<double>(image.utime - *last_frame_utime_) * 1e-3);
  if (out.estimate.odometry_rejected) {
    ++stats_.odometry_rejected;
    stats_.reject({"implausible_jump", config_.channels.odometry +
                                           ": VO delta beyond max_speed/max_turn_rate ignored"});
  }
  last_frame_utime_ = image.utime;
  ++stats_.frames_processed;
  return out;
}

}  // namespace raymcl::service
