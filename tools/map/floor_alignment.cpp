#include "floor_alignment.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "text_format.hpp"

namespace raymcl::map_tool {

namespace {

constexpr double kDegree = M_PI / 180.0;

struct Facet {
  Eigen::Vector3d centroid;
  Eigen::Vector3d normal;  ///< Unit, as the triangle's winding gives it.
  double area = 0.0;
};

std::vector<Facet> facets_of(const TriangleMesh& mesh) {
  std::vector<Facet> out;
  out.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[static_cast<std::size_t>(t[0])].cast<double>();
    const Eigen::Vector3d b = mesh.vertices[static_cast<std::size_t>(t[1])].cast<double>();
    const Eigen::Vector3d c = mesh.vertices[static_cast<std::size_t>(t[2])].cast<double>();
    const Eigen::Vector3d n = (b - a).cross(c - a);
    const double twice_area = n.norm();
    if (!(twice_area > 0.0)) continue;
    out.push_back({(a + b + c) / 3.0, n / twice_area, 0.5 * twice_area});
  }
  return out;
}

Pose3d transform_for(const Eigen::Vector3d& up, double floor_height) {
  Pose3d T = Pose3d::Identity();
  T.linear() = Eigen::Quaterniond::FromTwoVectors(up, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.0, 0.0, -floor_height);
  return T;
}

/// The floor slab along `up`: the lowest peak of horizontal area, summed over a slab of
/// ±plane_tolerance, that holds at least min_area and lies below `max_height`.
struct Slab {
  bool found = false;
  double height = 0.0;  ///< Area-weighted mean height of the slab's facets.
  double area = 0.0;
  double largest_area = 0.0;  ///< The best slab of any area below max_height (for messages).
  double largest_height = 0.0;
};

Slab find_floor_slab(const std::vector<Facet>& facets, const Eigen::Vector3d& up, double max_height,
                     const FloorSettings& s) {
  const double cos_tolerance = std::cos(s.horizontal_tolerance_deg * kDegree);
  std::vector<std::pair<double, double>> horizontal;  // (height, area)
  for (const Facet& f : facets) {
    const double h = up.dot(f.centroid);
    if (std::abs(up.dot(f.normal)) >= cos_tolerance && h < max_height)
      horizontal.emplace_back(h, f.area);
  }
  Slab slab;
  if (horizontal.empty()) return slab;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& [h, a] : horizontal) {
    lo = std::min(lo, h);
    hi = std::max(hi, h);
  }
  // Bins of a quarter tolerance; a slab is the bins within ±tolerance of its centre.
  const double bin = s.plane_tolerance_m / 4.0;
  const std::size_t bins = static_cast<std::size_t>((hi - lo) / bin) + 1;
  std::vector<double> area(bins + 1, 0.0);
  for (const auto& [h, a] : horizontal) area[static_cast<std::size_t>((h - lo) / bin)] += a;
  std::vector<double> prefix(bins + 2, 0.0);
  for (std::size_t i = 0; i <= bins; ++i) prefix[i + 1] = prefix[i] + area[i];
  auto window = [&](std::size_t i) {
    const std::size_t a = i >= 4 ? i - 4 : 0, b = std::min(bins, i + 4);
    return prefix[b + 1] - prefix[a];
  };
  std::size_t peak = bins + 1;
  for (std::size_t i = 0; i <= bins; ++i) {
    const double w = window(i);
    if (w > slab.largest_area) {
      slab.largest_area = w;
      slab.largest_height = lo + (i + 0.5) * bin;
    }
    if (peak > bins && w >= s.min_area_m2) peak = i;
  }
  if (peak > bins) return slab;
  while (peak + 1 <= bins && window(peak + 1) >= window(peak)) ++peak;
  const double centre = lo + (peak + 0.5) * bin;
  double sum = 0.0, weight = 0.0;
  for (const auto& [h, a] : horizontal)
    if (std::abs(h - centre) <= s.plane_tolerance_m) {
      sum += a * h;
      weight += a;
    }
  slab.found = true;
  slab.height = sum / weight;
  slab.area = weight;
  return slab;
}

double lowest_camera_height(const std::vector<Pose3d>& T_in_cams, const Eigen::Vector3d& up) {
  double lowest = std::numeric_limits<double>::infinity();
  for (const Pose3d& T : T_in_cams) lowest = std::min(lowest, up.dot(T.translation()));
  return lowest;
}

double mean_camera_height(const std::vector<Pose3d>& T_in_cams, const Eigen::Vector3d& up) {
  double sum = 0.0;
  for (const Pose3d& T : T_in_cams) sum += up.dot(T.translation());
  return T_in_cams.empty() ? 0.0 : sum / static_cast<double>(T_in_cams.size());
}

/// Height of the lowest 1 % of the area along `up`.
double low_percentile_height(const std::vector<Facet>& facets, const Eigen::Vector3d& up) {
  std::vector<std::pair<double, double>> heights;
  double total = 0.0;
  for (const Facet& f : facets) {
    heights.emplace_back(up.dot(f.centroid), f.area);
    total += f.area;
  }
  std::sort(heights.begin(), heights.end());
  double below = 0.0;
  for (const auto& [h, a] : heights)
    if ((below += a) >= 0.01 * total) return h;
  return heights.back().first;
}

FloorAlignment finish(const Eigen::Vector3d& up, const Slab& slab, double height,
                      const std::vector<Pose3d>& T_in_cams) {
  FloorAlignment out;
  out.up_in = up;
  out.floor_found = slab.found;
  out.floor_area_m2 = slab.area;
  out.T_out_in = transform_for(up, height);
  out.floor_below_cameras_m = mean_camera_height(T_in_cams, up) - height;
  return out;
}

}  // namespace

Eigen::Vector3d read_gravity_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  Eigen::Vector3d g;
  if (!(in >> g.x() >> g.y() >> g.z()))
    throw std::runtime_error(path + ": expected a gravity vector (three numbers)");
  std::string more;
  if (in >> more) throw std::runtime_error(path + ": more than three numbers ('" + more + "')");
  if (!g.allFinite() || !(g.norm() > 1e-9))
    throw std::runtime_error(path + ": the gravity vector is zero or not finite");
  return g;
}

FloorAlignment align_with_gravity(const TriangleMesh& mesh, const std::vector<Pose3d>& T_in_cams,
                                  const Eigen::Vector3d& gravity_in,
                                  const FloorSettings& settings) {
  if (!gravity_in.allFinite() || !(gravity_in.norm() > 1e-9))
    throw std::invalid_argument("the gravity vector is zero or not finite");
  const std::vector<Facet> facets = facets_of(mesh);
  if (facets.empty()) throw std::invalid_argument("no triangles to find the floor in");
  const Eigen::Vector3d up = -gravity_in.normalized();
  const double max_height = lowest_camera_height(T_in_cams, up) - settings.camera_clearance_m;
  const Slab slab = find_floor_slab(facets, up, max_height, settings);
  const double height = slab.found ? slab.height : low_percentile_height(facets, up);
  FloorAlignment out = finish(up, slab, height, T_in_cams);
  out.summary = slab.found
                    ? tools::format(
                          "up from gravity; floor: %.2f m2 of horizontal surface, %.2f m below "
                          "the cameras on average",
                          slab.area, out.floor_below_cameras_m)
                    : tools::format(
                          "up from gravity; no floor of %.2f m2 below the cameras (largest "
                          "horizontal surface %.2f m2): z = 0 is the lowest 1%% of the surface, "
                          "%.2f m below the cameras on average",
                          settings.min_area_m2, slab.largest_area, out.floor_below_cameras_m);
  return out;
}

FloorAlignment align_to_floor(const TriangleMesh& mesh, const std::vector<Pose3d>& T_in_cams,
                              const FloorSettings& settings) {
  const std::vector<Facet> facets = facets_of(mesh);
  if (facets.empty()) throw std::invalid_argument("no triangles to find the floor in");
  Eigen::Vector3d prior = Eigen::Vector3d::Zero();
  for (const Pose3d& T : T_in_cams) prior -= T.linear().col(1);  // optical −Y is the camera's up
  if (!(prior.norm() > 1e-6)) throw std::invalid_argument("no camera poses to find up from");
  prior.normalize();

  // The dominant direction of the roughly horizontal facets (floor, tables, counters, all
  // parallel): the area-weighted normal that has most area within 10° of it, refined by
  // averaging within 10° and then 5°.
  const double cos_prior = std::cos(settings.prior_tolerance_deg * kDegree);
  std::vector<const Facet*> candidates;
  std::vector<Eigen::Vector3d> oriented;
  for (const Facet& f : facets) {
    const double c = prior.dot(f.normal);
    if (std::abs(c) >= cos_prior) {
      candidates.push_back(&f);
      oriented.push_back(c >= 0.0 ? f.normal : Eigen::Vector3d(-f.normal));
    }
  }
  if (candidates.empty())
    throw std::runtime_error("no surface within " +
                             tools::format("%.0f", settings.prior_tolerance_deg) +
                             " deg of horizontal to find the floor in (--up floor); use --gravity");
  auto area_near = [&](const Eigen::Vector3d& direction, double max_angle_deg,
                       Eigen::Vector3d* mean) {
    const double cos_max = std::cos(max_angle_deg * kDegree);
    double area = 0.0;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < candidates.size(); ++i)
      if (direction.dot(oriented[i]) >= cos_max) {
        area += candidates[i]->area;
        sum += candidates[i]->area * oriented[i];
      }
    if (mean) *mean = sum.norm() > 0.0 ? Eigen::Vector3d(sum.normalized()) : direction;
    return area;
  };
  const std::size_t stride = std::max<std::size_t>(1, candidates.size() / 400);
  Eigen::Vector3d up = prior;
  double best = -1.0;
  for (std::size_t i = 0; i < candidates.size(); i += stride) {
    const double area = area_near(oriented[i], 10.0, nullptr);
    if (area > best) {
      best = area;
      up = oriented[i];
    }
  }
  area_near(up, 10.0, &up);
  area_near(up, 5.0, &up);

  // The floor along that direction, then the floor slab's own plane (a weighted least-squares
  // fit of its facet centroids), twice, each time with the facets near the last plane.
  const Slab first = find_floor_slab(
      facets, up, lowest_camera_height(T_in_cams, up) - settings.camera_clearance_m, settings);
  if (!first.found)
    throw std::runtime_error(tools::format(
        "no floor found (--up floor): no horizontal surface of %.2f m2 below the cameras (largest "
        "%.2f m2, %.2f m below them); use --gravity FILE",
        settings.min_area_m2, first.largest_area,
        mean_camera_height(T_in_cams, up) - first.largest_height));
  double height = first.height;
  const double cos_horizontal = std::cos(settings.horizontal_tolerance_deg * kDegree);
  for (int round = 0; round < 2; ++round) {
    double weight = 0.0;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    std::vector<const Facet*> slab;
    for (const Facet& f : facets)
      if (std::abs(up.dot(f.normal)) >= cos_horizontal &&
          std::abs(up.dot(f.centroid) - height) <= settings.plane_tolerance_m) {
        slab.push_back(&f);
        weight += f.area;
        mean += f.area * f.centroid;
      }
    mean /= weight;
    Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
    for (const Facet* f : slab)
      scatter += f->area * (f->centroid - mean) * (f->centroid - mean).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(scatter / weight);
    // A strip too narrow to fix its own tilt (second axis under 10 cm σ) keeps the direction.
    if (solver.eigenvalues()[1] < 0.01) break;
    Eigen::Vector3d normal = solver.eigenvectors().col(0);
    if (normal.dot(up) < 0.0) normal = -normal;
    up = normal;
    height = up.dot(mean);
  }
  Slab slab = first;
  slab.height = height;
  FloorAlignment out = finish(up, slab, height, T_in_cams);
  out.summary = tools::format(
      "up from the floor plane (%.2f deg from the cameras' mean up); floor: %.2f m2 of "
      "horizontal surface, %.2f m below the cameras on average",
      std::acos(std::clamp(up.dot(prior), -1.0, 1.0)) / kDegree, slab.area,
      out.floor_below_cameras_m);
  return out;
}

}  // namespace raymcl::map_tool
