#include "raymcl/relocalizer.hpp"

#include <cmath>
#include <stdexcept>

#include "raymcl/likelihood.hpp"
#include "raymcl/parallel.hpp"
#include "raymcl/random.hpp"

namespace raymcl {

Relocalizer::Relocalizer(const RelocalizerParams& params, std::uint64_t seed, double tempering)
    : params_(params), seed_(seed), switch_threshold_(params.switch_log_ratio * tempering) {
  if (!(tempering >= 0.0) || !std::isfinite(tempering))
    throw std::invalid_argument("relocalizer: tempering must be finite and >= 0");
  if (!(params.switch_log_ratio > 0.0) || !(params.max_search_s > params.min_lead_s) ||
      !(params.min_lead_s >= 0.0) || !(params.cooldown_s >= 0.0) ||
      !(params.confirm_distance_m >= 0.0) || !(params.confirm_heading_deg >= 0.0) ||
      params.verify_searches < 0 || !(params.verify_delay_s >= 0.0) ||
      !std::isfinite(params.switch_log_ratio) || !std::isfinite(params.max_search_s) ||
      !std::isfinite(params.cooldown_s))
    throw std::invalid_argument(
        "relocalizer: need switch_log_ratio > 0, 0 <= min_lead_s < max_search_s, cooldown and "
        "confirmation bounds >= 0, all finite");
}

int Relocalizer::start(int particles, const GlobalPrior& prior,
                       const std::optional<FloorObservation>& floor,
                       const MotionNoiseParams& motion, const WeighRange& weigh,
                       const GlobalSearchParams& search, std::uint64_t first_frame,
                       std::size_t max_weighings, int ceiling, const ResamplingParams& resampling) {
  if (active_ || cooldown_left_s_ > 0.0 || particles < 1) return 0;
  candidate_.particles.assign(static_cast<std::size_t>(particles), Particle{});
  parallel_for(candidate_.size(), 256, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      RandomStream rng(seed_, first_frame, i, StreamPurpose::kRecovery);
      candidate_.particles[i] = prior.sample(rng, i, candidate_.size(), floor);
      candidate_.particles[i].velocity = sample_initial_velocity(motion, rng);
    }
  });
  candidate_.reset_weights();
  active_ = true;
  log_ratio_ = 0.0;
  age_s_ = lead_s_ = 0.0;
  ++searches_;
  if (search.rounds <= 0) {
    candidate_.log_likelihood.resize(candidate_.size());
    weigh(candidate_, 0, candidate_.size());
    candidate_.log_weights = candidate_.log_likelihood;
    normalize_log_weights(candidate_.log_weights, candidate_.weights);
    return 1;
  }
  search_.emplace(search, seed_, first_frame);
  search_frame_ = first_frame;
  recorded_.clear();
  if (!search_->advance(candidate_, weigh, max_weighings)) return search.rounds;
  const int rounds = search_->rounds();
  finish_search(motion, resampling, ceiling);
  return rounds;
}

void Relocalizer::continue_search(const WeighRange& weigh, std::size_t max_weighings,
                                  const MotionNoiseParams& motion,
                                  const ResamplingParams& resampling, int ceiling) {
  if (search_ && search_->advance(candidate_, weigh, max_weighings))
    finish_search(motion, resampling, ceiling);
}

void Relocalizer::finish_search(const MotionNoiseParams& motion, const ResamplingParams& resampling,
                                int ceiling) {
  search_.reset();
  if (static_cast<int>(candidate_.size()) > ceiling) {
    RandomStream rng(seed_, search_frame_, 1, StreamPurpose::kResample);
    kld_resample(candidate_, resampling, ceiling, rng);
  }
  // The candidate stands where the search's frame saw it: bring it to the present.
  for (const RecordedMotion& m : recorded_)
    predict_particles(candidate_, m.odometry, m.dt, m.seconds_without_odometry, motion, seed_,
                      m.frame);
  recorded_.clear();
}

void Relocalizer::predict(const std::optional<Odometry>& odometry, double dt,
                          double seconds_without_odometry, const MotionNoiseParams& motion,
                          std::uint64_t frame) {
  if (search_)
    recorded_.push_back({odometry, dt, seconds_without_odometry, frame});
  else if (active_)
    predict_particles(candidate_, odometry, dt, seconds_without_odometry, motion, seed_, frame);
}

RelocalizationEvent Relocalizer::step(const Weigh& weigh, double cloud_log_evidence,
                                      const PoseEstimate& cloud_estimate,
                                      const ClusterParams& cluster,
                                      const ResamplingParams& resampling, double dt,
                                      std::uint64_t frame, int ceiling) {
  if (!active_) return RelocalizationEvent::kNone;
  if (search_) throw std::logic_error("relocalizer: step() while the search runs");
  weigh(candidate_);
  // The candidate's evidence for this frame: its predictive distribution (weights before this
  // frame) times the frame's likelihood, summed: log Σ w_i p(z | x_i).
  std::vector<double> log_prior_weighted(candidate_.size());
  for (std::size_t i = 0; i < candidate_.size(); ++i)
    log_prior_weighted[i] =
        std::log(std::max(candidate_.weights[i], 1e-300)) + candidate_.log_likelihood[i];
  std::vector<double> scratch;
  const double log_evidence = normalize_log_weights(log_prior_weighted, scratch);
  for (std::size_t i = 0; i < candidate_.size(); ++i)
    candidate_.log_weights[i] += candidate_.log_likelihood[i];
  normalize_log_weights(candidate_.log_weights, candidate_.weights);
  if (std::isfinite(log_evidence) && std::isfinite(cloud_log_evidence))
    log_ratio_ += log_evidence - cloud_log_evidence;
  const double seconds = std::isfinite(dt) ? std::max(dt, 0.0) : 0.0;
  age_s_ += seconds;
  lead_s_ = log_ratio_ > 0.0 ? lead_s_ + seconds : 0.0;

  if (log_ratio_ >= switch_threshold_ && lead_s_ >= params_.min_lead_s)
    return RelocalizationEvent::kSwitched;
  double mass = 0.0;
  const PoseEstimate estimate =
      heaviest_cluster_estimate(candidate_.poses(), candidate_.weights, cluster, &mass);
  const double distance =
      (estimate.T_map_body.translation() - cloud_estimate.T_map_body.translation()).norm();
  const double heading_deg = std::abs(wrap_angle(body_heading(estimate.T_map_body) -
                                                 body_heading(cloud_estimate.T_map_body))) *
                             180.0 / M_PI;
  if (mass >= 0.5 && distance <= params_.confirm_distance_m &&
      heading_deg <= params_.confirm_heading_deg) {
    drop(false);
    return RelocalizationEvent::kConfirmed;
  }
  if (age_s_ >= params_.max_search_s || log_ratio_ <= -switch_threshold_) {
    drop(true);
    return RelocalizationEvent::kAbandoned;
  }
  RandomStream rng(seed_, frame, 0, StreamPurpose::kResample);
  kld_resample(candidate_, resampling, ceiling, rng);
  return RelocalizationEvent::kNone;
}

void Relocalizer::tick(double dt) {
  if (!active_ && std::isfinite(dt)) cooldown_left_s_ = std::max(0.0, cooldown_left_s_ - dt);
}

ParticleCloud Relocalizer::take() {
  ParticleCloud out = std::move(candidate_);
  drop(false);
  return out;
}

void Relocalizer::reset() {
  drop(false);
  cooldown_left_s_ = 0.0;
}

void Relocalizer::drop(bool cooldown) {
  active_ = false;
  search_.reset();
  recorded_.clear();
  candidate_ = ParticleCloud{};
  log_ratio_ = 0.0;
  age_s_ = lead_s_ = 0.0;
  if (cooldown) cooldown_left_s_ = params_.cooldown_s;
}

}  // namespace raymcl
