#include "surface_distance.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "raymcl/parallel.hpp"
#include "raymcl/random.hpp"

namespace raymcl::map_tool {

namespace {

/// The grid never has more cells than this (its offsets take 8 bytes each): a large map gets
/// cells coarser than max_distance, which only makes a query visit more triangles.
constexpr double kMaxCells = 4e6;

Eigen::Vector3d corner(const TriangleMesh& mesh, const Eigen::Vector3i& t, int k) {
  return mesh.vertices[static_cast<std::size_t>(t[k])].cast<double>();
}

}  // namespace

std::vector<Eigen::Vector3d> sample_surface(const TriangleMesh& mesh, std::size_t count,
                                            std::uint64_t seed,
                                            std::vector<std::size_t>* triangles) {
  std::vector<double> cumulative;
  cumulative.reserve(mesh.triangles.size());
  double total = 0.0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = corner(mesh, t, 0), b = corner(mesh, t, 1), c = corner(mesh, t, 2);
    total += 0.5 * (b - a).cross(c - a).norm();
    cumulative.push_back(total);
  }
  std::vector<Eigen::Vector3d> points;
  if (!(total > 0.0)) return points;
  RandomStream rng(seed);
  points.reserve(count);
  for (std::size_t n = 0; n < count; ++n) {
    const double pick = rng.uniform() * total;
    const std::size_t i = std::min<std::size_t>(
        static_cast<std::size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), pick) -
                                 cumulative.begin()),
        cumulative.size() - 1);
    const auto& t = mesh.triangles[i];
    if (triangles) triangles->push_back(i);
    // Uniform on the triangle: fold the unit square's upper half onto the lower.
    double u = rng.uniform(), v = rng.uniform();
    if (u + v > 1.0) {
      u = 1.0 - u;
      v = 1.0 - v;
    }
    const Eigen::Vector3d a = corner(mesh, t, 0);
    points.push_back(a + u * (corner(mesh, t, 1) - a) + v * (corner(mesh, t, 2) - a));
  }
  return points;
}

Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                          const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  // Voronoi regions of the vertices, then the edges, then the face (barycentric coordinates).
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + (d1 / (d1 - d3)) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denominator = va + vb + vc;
  if (!(std::abs(denominator) > 0.0)) return a;  // Degenerate triangle.
  const double v = vb / denominator, w = vc / denominator;
  return a + v * ab + w * ac;
}

SurfaceDistance::SurfaceDistance(const TriangleMesh& mesh, double max_distance)
    : max_distance_(max_distance) {
  if (!(max_distance > 0.0) || !std::isfinite(max_distance))
    throw std::invalid_argument("SurfaceDistance: max_distance must be positive");
  if (mesh.triangles.empty()) throw std::invalid_argument("SurfaceDistance: empty mesh");
  Eigen::AlignedBox3d box;
  for (const auto& t : mesh.triangles) {
    a_.push_back(corner(mesh, t, 0));
    b_.push_back(corner(mesh, t, 1));
    c_.push_back(corner(mesh, t, 2));
    box.extend(a_.back());
    box.extend(b_.back());
    box.extend(c_.back());
  }
  // Cells about a typical triangle across hold a few triangles each; a query searches
  // shells of cells outwards until no nearer triangle can remain (or max_distance is reached).
  double area = 0.0;
  for (std::size_t n = 0; n < a_.size(); ++n)
    area += 0.5 * (b_[n] - a_[n]).cross(c_[n] - a_[n]).norm();
  const double typical = std::sqrt(2.0 * area / static_cast<double>(a_.size()));
  const Eigen::Vector3d extent = box.sizes().array() + 2.0 * max_distance;
  cell_ = std::max({typical, 1e-4, std::cbrt(extent.prod() / kMaxCells)});
  origin_ = box.min().array() - max_distance;
  cells_ = (extent / cell_).array().ceil().cast<int>().max(1);

  // Each triangle goes into every cell of its bounding box whose centre lies within half a cell
  // diagonal of it (the cells it passes through), sorted into compressed rows by cell.
  std::vector<std::pair<std::int64_t, std::uint32_t>> entries;
  const double half_diagonal = 0.5 * std::sqrt(3.0) * cell_;
  for (std::size_t n = 0; n < a_.size(); ++n) {
    Eigen::AlignedBox3d tb(a_[n]);
    tb.extend(b_[n]);
    tb.extend(c_[n]);
    const Eigen::Array3i lo = ((tb.min() - origin_) / cell_).array().floor().cast<int>().max(0);
    const Eigen::Array3i hi =
        ((tb.max() - origin_) / cell_).array().floor().cast<int>().min(cells_ - 1);
    for (int i = lo.x(); i <= hi.x(); ++i)
      for (int j = lo.y(); j <= hi.y(); ++j)
        for (int k = lo.z(); k <= hi.z(); ++k) {
          const Eigen::Vector3d centre =
              origin_ + cell_ * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
          if ((closest_point_on_triangle(centre, a_[n], b_[n], c_[n]) - centre).norm() <=
              half_diagonal)
            entries.emplace_back(key(i, j, k), static_cast<std::uint32_t>(n));
        }
  }
  std::sort(entries.begin(), entries.end());
  const std::int64_t total_cells = static_cast<std::int64_t>(cells_.x()) * cells_.y() * cells_.z();
  cell_start_.assign(static_cast<std::size_t>(total_cells) + 1, 0);
  cell_triangles_.reserve(entries.size());
  for (const auto& [cell, triangle] : entries) {
    ++cell_start_[static_cast<std::size_t>(cell) + 1];
    cell_triangles_.push_back(triangle);
  }
  for (std::size_t n = 1; n < cell_start_.size(); ++n) cell_start_[n] += cell_start_[n - 1];
}

std::int64_t SurfaceDistance::key(std::int64_t i, std::int64_t j, std::int64_t k) const {
  return (i * cells_.y() + j) * cells_.z() + k;
}

double SurfaceDistance::distance(const Eigen::Vector3d& p) const {
  const Eigen::Array3d in_cells = (p - origin_).array() / cell_;
  const Eigen::Array3i centre = in_cells.floor().cast<int>();
  const Eigen::Array3d offset = in_cells - in_cells.floor();
  const double wall = cell_ * offset.min(1.0 - offset).minCoeff();
  const int max_shell = static_cast<int>(std::ceil(max_distance_ / cell_)) + 1;
  double best = max_distance_ * max_distance_;
  for (int shell = 0; shell <= max_shell; ++shell) {
    // The cells at Chebyshev distance `shell` from p's cell, clipped to the grid.
    const Eigen::Array3i lo = (centre - shell).max(0), hi = (centre + shell).min(cells_ - 1);
    for (int i = lo.x(); i <= hi.x(); ++i)
      for (int j = lo.y(); j <= hi.y(); ++j)
        for (int k = lo.z(); k <= hi.z(); ++k) {
          const Eigen::Array3i at(i, j, k);
          if ((at - centre).abs().maxCoeff() != shell) continue;
          const auto cell = static_cast<std::size_t>(key(i, j, k));
          for (std::int64_t n = cell_start_[cell]; n < cell_start_[cell + 1]; ++n) {
            const std::uint32_t t = cell_triangles_[static_cast<std::size_t>(n)];
            best = std::min(best,
                            (closest_point_on_triangle(p, a_[t], b_[t], c_[t]) - p).squaredNorm());
          }
        }
    // Anything in a farther shell is at least this far from p: to its cell's nearest wall, plus
    // `shell` cells.
    const double reach = wall + shell * cell_;
    if (best <= reach * reach) break;
  }
  return std::sqrt(best);
}

std::vector<double> SurfaceDistance::distances(const std::vector<Eigen::Vector3d>& points) const {
  std::vector<double> out(points.size());
  parallel_for(points.size(), 256, [&](std::size_t begin, std::size_t end) {
    for (std::size_t n = begin; n < end; ++n) out[n] = distance(points[n]);
  });
  return out;
}

DistanceStats distance_stats(std::vector<double> d) {
  DistanceStats s;
  s.count = d.size();
  if (d.empty()) return s;
  std::sort(d.begin(), d.end());
  double sum = 0.0;
  for (const double x : d) sum += x;
  auto quantile = [&](double q) {
    return d[std::min(d.size() - 1, static_cast<std::size_t>(q * static_cast<double>(d.size())))];
  };
  s.mean = sum / static_cast<double>(d.size());
  s.median = quantile(0.5);
  s.p95 = quantile(0.95);
  s.p99 = quantile(0.99);
  s.max = d.back();
  return s;
}

}  // namespace raymcl::map_tool
