#include "path_generator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "raymcl/random.hpp"
#include "sim_streams.hpp"

namespace raymcl::sim {

namespace {

constexpr int kGoalAttempts = 40;
// A tour spreads one waypoint per this much free area (m²), between kTourMin and kTourMax.
constexpr double kTourAreaPerWaypoint = 8.0;
constexpr int kTourMin = 3;
constexpr int kTourMax = 30;

/// One piece of the walk: a straight move at a fixed heading, or a turn in place.
struct Leg {
  double t0 = 0.0, t1 = 0.0;
  Eigen::Vector2d p0 = Eigen::Vector2d::Zero(), p1 = Eigen::Vector2d::Zero();
  double floor0 = 0.0, floor1 = 0.0;
  double yaw0 = 0.0, yaw1 = 0.0;
};

/// Builds the legs as waypoints arrive, until the walk is long enough.
class Walk {
 public:
  Walk(const FreeSpace& free_space, const PathOptions& options, const FrameTiming& timing,
       const Eigen::Vector2d& start)
      : free_space_(free_space), options_(options), timing_(timing), position_(start) {
    waypoints_.push_back(start);
    needed_time_ = timing.frames > 0 ? (timing.frames - 1) / timing.rate_hz : 0.0;
  }

  bool done() const {
    return timing_.frames > 0 ? time_ >= needed_time_ && !legs_.empty()
                              : length_ >= options_.length_m;
  }

  /// Walks to `target` (a clear straight line from the current position).
  void go_to(const Eigen::Vector2d& target) {
    if (done()) return;
    const Eigen::Vector2d delta = target - position_;
    double distance = delta.norm();
    if (distance < 1e-9) return;
    const double heading = std::atan2(delta.y(), delta.x());
    const double floor0 = free_space_.floor_at(position_.x(), position_.y());
    const double floor1 = free_space_.floor_at(target.x(), target.y());
    if (legs_.empty()) {
      yaw_ = heading;
    } else {
      const double turn = wrap_angle(heading - yaw_);
      if (std::abs(turn) > 1e-9) {
        Leg leg{time_,     time_ + std::abs(turn) / options_.turn_rate_rad,
                position_, position_,
                floor0,    floor0,
                yaw_,      yaw_ + turn};
        legs_.push_back(leg);
        time_ = leg.t1;
        yaw_ = heading;
      }
    }
    double fraction = 1.0;
    if (timing_.frames == 0 && length_ + distance > options_.length_m) {
      fraction = (options_.length_m - length_) / distance;
      distance = options_.length_m - length_;
    }
    const Eigen::Vector2d end = position_ + fraction * delta;
    Leg leg{time_,  time_ + distance / options_.speed_mps, position_, end,
            floor0, floor0 + fraction * (floor1 - floor0), heading,   heading};
    legs_.push_back(leg);
    time_ = leg.t1;
    length_ += distance;
    position_ = end;
    waypoints_.push_back(end);
  }

  void go_along(const std::vector<Eigen::Vector2d>& route) {
    for (std::size_t i = 1; i < route.size() && !done(); ++i) go_to(route[i]);
  }

  /// The walk sampled at the frame rate, with the hand-held wobble.
  GeneratedPath sample(const HandheldWobble& wobble) const {
    GeneratedPath path;
    path.waypoints = waypoints_;
    path.length_m = length_;
    const int frames = timing_.frames > 0
                           ? timing_.frames
                           : static_cast<int>(std::floor(time_ * timing_.rate_hz + 1e-9)) + 1;
    std::size_t leg = 0;
    for (int k = 0; k < frames; ++k) {
      const double t = k / timing_.rate_hz;
      while (leg + 1 < legs_.size() && t > legs_[leg].t1) ++leg;
      Eigen::Vector2d p = position_;
      double floor = free_space_.floor_at(position_.x(), position_.y()), yaw = yaw_;
      if (!legs_.empty()) {
        const Leg& l = legs_[leg];
        const double s = l.t1 > l.t0 ? std::clamp((t - l.t0) / (l.t1 - l.t0), 0.0, 1.0) : 1.0;
        p = l.p0 + s * (l.p1 - l.p0);
        floor = l.floor0 + s * (l.floor1 - l.floor0);
        yaw = l.yaw0 + s * (l.yaw1 - l.yaw0);
      }
      const Wobble w = wobble.at(t);
      Pose3d T_map_cam = Pose3d::Identity();
      T_map_cam.linear() =
          rpy_to_rotation(w.roll, w.pitch, wrap_angle(yaw + w.yaw)) * R_body_optical();
      T_map_cam.translation() = Eigen::Vector3d(p.x(), p.y(), floor + w.height_m);
      path.T_map_cam.push_back(T_map_cam);
    }
    return path;
  }

  const Eigen::Vector2d& position() const { return position_; }

 private:
  const FreeSpace& free_space_;
  const PathOptions& options_;
  const FrameTiming& timing_;
  Eigen::Vector2d position_;
  double yaw_ = 0.0;
  double time_ = 0.0;
  double length_ = 0.0;
  double needed_time_ = 0.0;
  std::vector<Leg> legs_;
  std::vector<Eigen::Vector2d> waypoints_;
};

/// Cells of the largest connected component: a walk can reach every one of them.
std::vector<int> largest_component(const FreeSpacePlanner& planner) {
  int best = 0;
  for (std::size_t i = 0; i < planner.cells().size(); ++i)
    if (planner.component_size(static_cast<int>(i)) > planner.component_size(best))
      best = static_cast<int>(i);
  std::vector<int> cells;
  for (std::size_t i = 0; i < planner.cells().size(); ++i)
    if (planner.component(static_cast<int>(i)) == planner.component(best))
      cells.push_back(static_cast<int>(i));
  return cells;
}

int pick(const std::vector<int>& cells, RandomStream& rng) {
  return cells[std::min(cells.size() - 1, static_cast<std::size_t>(
                                              rng.uniform() * static_cast<double>(cells.size())))];
}

/// Tour waypoints: farthest-point sampling over roomy cells, visited in nearest-neighbour order.
std::vector<int> tour_waypoints(const FreeSpacePlanner& planner, const std::vector<int>& component,
                                int start, double cell_area) {
  double roomiest = 0.0;
  for (const int c : component) roomiest = std::max(roomiest, planner.wall_distance(c));
  const double roomy = std::min(0.75, 0.5 * roomiest);
  std::vector<int> candidates;
  for (const int c : component)
    if (planner.wall_distance(c) >= roomy) candidates.push_back(c);
  const int count =
      std::clamp(static_cast<int>(std::lround(component.size() * cell_area / kTourAreaPerWaypoint)),
                 kTourMin, kTourMax);
  std::vector<int> chosen{start};
  std::vector<double> nearest(candidates.size(), std::numeric_limits<double>::infinity());
  while (static_cast<int>(chosen.size()) < count) {
    std::size_t best = 0;
    double best_distance = -1.0;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      nearest[i] = std::min(nearest[i],
                            (planner.centre(candidates[i]) - planner.centre(chosen.back())).norm());
      if (nearest[i] > best_distance) best_distance = nearest[i], best = i;
    }
    if (best_distance <= 1.0 && chosen.size() >= 2) break;  // The space is covered.
    if (best_distance <= 0.0) break;                        // Nothing left to choose.
    chosen.push_back(candidates[best]);
  }
  std::vector<int> order{start};
  std::vector<char> used(chosen.size(), 0);
  used[0] = 1;
  for (std::size_t n = 1; n < chosen.size(); ++n) {
    std::size_t next = 0;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < chosen.size(); ++i) {
      const double d = (planner.centre(chosen[i]) - planner.centre(order.back())).norm();
      if (!used[i] && d < best) best = d, next = i;
    }
    used[next] = 1;
    order.push_back(chosen[next]);
  }
  return order;
}

}  // namespace

GeneratedPath generate_path(const FreeSpacePlanner& planner, const FreeSpace& free_space,
                            const PathOptions& options, const FrameTiming& timing) {
  RandomStream rng(options.seed, 0, kPathStream, StreamPurpose::kSimulator);
  const std::vector<int> component = largest_component(planner);
  if (component.size() < 2) throw std::runtime_error("the free space is too small for a walk");
  const int start = pick(component, rng);
  Walk walk(free_space, options, timing, planner.centre(start));
  WobbleOptions wobble_options = options.wobble;
  wobble_options.seed = options.seed;
  const HandheldWobble wobble(wobble_options);

  int current = start;
  if (options.kind == PathKind::kRandom) {
    while (!walk.done()) {
      bool moved = false;
      for (int attempt = 0; attempt < kGoalAttempts && !moved; ++attempt) {
        const int goal = pick(component, rng);
        const double distance = (planner.centre(goal) - planner.centre(current)).norm();
        if (goal == current ||
            (distance < options.min_goal_distance_m && attempt < kGoalAttempts / 2))
          continue;
        const std::vector<Eigen::Vector2d> route = planner.plan(current, goal);
        if (route.size() < 2) continue;
        walk.go_along(route);
        current = goal;
        moved = true;
      }
      if (!moved)
        throw std::runtime_error("no clear walk through the free space (try a smaller --margin)");
    }
  } else {
    const double cell_area = free_space.options().cell_size * free_space.options().cell_size;
    const std::vector<int> stops = tour_waypoints(planner, component, start, cell_area);
    while (!walk.done()) {
      bool moved = false;
      for (std::size_t i = 1; i <= stops.size() && !walk.done(); ++i) {
        const int goal = stops[i % stops.size()];  // ... and back to the start: a loop.
        const std::vector<Eigen::Vector2d> route = planner.plan(current, goal);
        if (route.size() < 2) continue;
        walk.go_along(route);
        current = goal;
        moved = true;
      }
      if (!moved)
        throw std::runtime_error("no clear tour through the free space (try a smaller --margin)");
    }
  }
  return walk.sample(wobble);
}

}  // namespace raymcl::sim
