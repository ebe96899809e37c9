#include "planar_walk.hpp"

#include <algorithm>
#include <cmath>

#include "raymcl/pose.hpp"

namespace raymcl::sim {

double PlanarWalk::Leg::fraction(double t) const {
  if (uniform) return t_full > t0 ? std::clamp((t - t0) / (t_full - t0), 0.0, 1.0) : 1.0;
  return profile.distance() > 0.0 ? profile.at(t - t0) / profile.distance() : 1.0;
}

PlanarWalk::PlanarWalk(const FreeSpace& free_space, const WalkLimits& limits,
                       const FrameTiming& timing, double length_m, std::vector<double> jump_times_s,
                       const Eigen::Vector2d& start)
    : free_space_(free_space),
      limits_(limits),
      timing_(timing),
      length_goal_m_(length_m),
      jump_times_(std::move(jump_times_s)),
      position_(start) {
  waypoints_.push_back(start);
  needed_time_ = timing.frames > 0 ? (timing.frames - 1) / timing.rate_hz : 0.0;
}

bool PlanarWalk::done() const {
  return timing_.frames > 0 ? time_ >= needed_time_ && !legs_.empty() : length_ >= length_goal_m_;
}

void PlanarWalk::add_leg(Leg leg, double distance) {
  const bool cut =
      next_jump_ < static_cast<int>(jump_times_.size()) && jump_times_[next_jump_] <= leg.t_full;
  leg.t1 = cut ? jump_times_[next_jump_] : leg.t_full;
  const double s = cut ? leg.fraction(leg.t1) : 1.0;
  legs_.push_back(leg);
  time_ = leg.t1;
  length_ += s * distance;
  position_ = leg.p0 + s * (leg.p1 - leg.p0);
  heading_ = leg.yaw0 + s * (leg.yaw1 - leg.yaw0);
  interrupted_ = cut;
}

void PlanarWalk::go_to(const Eigen::Vector2d& target) {
  if (done() || interrupted_) return;
  const Eigen::Vector2d delta = target - position_;
  double distance = delta.norm();
  if (distance < 1e-9) return;
  const double heading = std::atan2(delta.y(), delta.x());
  const double floor0 = free_space_.floor_at(position_.x(), position_.y());
  const double floor1 = free_space_.floor_at(target.x(), target.y());
  if (legs_.empty()) {
    heading_ = heading;
  } else {
    const double turn = wrap_angle(heading - heading_);
    if (std::abs(turn) > 1e-9) {
      Leg leg;
      leg.t0 = time_;
      leg.uniform = limits_.angular_accel_rad == 0.0;
      leg.profile = MotionProfile(std::abs(turn), limits_.turn_rate_rad, limits_.angular_accel_rad);
      leg.t_full = leg.uniform ? time_ + std::abs(turn) / limits_.turn_rate_rad
                               : time_ + leg.profile.duration();
      leg.p0 = leg.p1 = position_;
      leg.floor0 = leg.floor1 = floor0;
      leg.yaw0 = heading_;
      leg.yaw1 = heading_ + turn;
      add_leg(leg, 0.0);
      if (interrupted_) return;
      heading_ = heading;
    }
  }
  double fraction = 1.0;
  if (timing_.frames == 0 && length_ + distance > length_goal_m_) {
    fraction = (length_goal_m_ - length_) / distance;
    distance = length_goal_m_ - length_;
  }
  Leg leg;
  leg.t0 = time_;
  leg.uniform = limits_.accel_mps2 == 0.0;
  leg.profile = MotionProfile(distance, limits_.speed_mps, limits_.accel_mps2);
  leg.t_full = leg.uniform ? time_ + distance / limits_.speed_mps : time_ + leg.profile.duration();
  leg.p0 = position_;
  leg.p1 = position_ + fraction * delta;
  leg.floor0 = floor0;
  leg.floor1 = floor0 + fraction * (floor1 - floor0);
  leg.yaw0 = leg.yaw1 = heading;
  add_leg(leg, distance);
  if (!interrupted_) position_ = leg.p1;  // Exactly the end, not p0 + 1·(p1 − p0).
  waypoints_.push_back(position_);
}

void PlanarWalk::go_along(const std::vector<Eigen::Vector2d>& route) {
  for (std::size_t i = 1; i < route.size() && !done() && !interrupted_; ++i) go_to(route[i]);
}

void PlanarWalk::jump_to(const Eigen::Vector2d& position, double heading) {
  // A leg of no duration at the landing place: frames after the jump time start from it.
  Leg stay;
  stay.t0 = stay.t1 = stay.t_full = time_;
  stay.p0 = stay.p1 = position;
  stay.floor0 = stay.floor1 = free_space_.floor_at(position.x(), position.y());
  stay.yaw0 = stay.yaw1 = heading;
  legs_.push_back(stay);
  position_ = position;
  heading_ = heading;
  interrupted_ = false;
  ++next_jump_;
  waypoints_.push_back(position);
}

std::vector<WalkPoint> PlanarWalk::sample() const {
  const int frames = timing_.frames > 0
                         ? timing_.frames
                         : static_cast<int>(std::floor(time_ * timing_.rate_hz + 1e-9)) + 1;
  std::vector<WalkPoint> points;
  points.reserve(static_cast<std::size_t>(frames));
  std::size_t leg = 0;
  for (int k = 0; k < frames; ++k) {
    const double t = k / timing_.rate_hz;
    while (leg + 1 < legs_.size() && t > legs_[leg].t1) ++leg;
    WalkPoint w{position_, free_space_.floor_at(position_.x(), position_.y()), heading_};
    if (!legs_.empty()) {
      const Leg& l = legs_[leg];
      const double s = l.fraction(t);
      w.position = l.p0 + s * (l.p1 - l.p0);
      w.floor_z = l.floor0 + s * (l.floor1 - l.floor0);
      w.heading = l.yaw0 + s * (l.yaw1 - l.yaw0);
    }
    points.push_back(w);
  }
  return points;
}

}  // namespace raymcl::sim
