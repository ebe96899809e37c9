#include "raymcl/free_space.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <unordered_set>

#include "raymcl/detail/embree_ray.hpp"
#include "raymcl/parallel.hpp"

namespace raymcl {

namespace {

// A surface counts as floor or ceiling when its normal is within ~45° of vertical.
constexpr float kHorizontalNz = 0.7f;
// The camera's top position must sit at least this far below whatever is above the floor.
constexpr float kHeadroom = 0.05f;
// The floor around the cell (probes at ±kProbeFraction·wall_margin) must be this flat; this
// rejects wall tops, furniture edges and other ledges too small to stand a camera on.
constexpr float kFloorStep = 0.1f;
constexpr float kProbeFraction = 0.7f;
// Horizontal rays look this far for the inside-a-solid vote (clearance needs only wall_margin).
constexpr float kInsideProbeRange = 4.0f;
// Minimum one-sided back-face hits (and no front-face hit) to call a position inside a solid.
constexpr int kInsideMinVotes = 3;
// Step past a hit when walking down the column (m); also merges coincident surfaces.
constexpr float kColumnStep = 1e-4f;
constexpr int kMaxColumnHits = 32;

struct Hit {
  float t = std::numeric_limits<float>::infinity();
  unsigned triangle = RTC_INVALID_GEOMETRY_ID;
  bool hit() const { return triangle != RTC_INVALID_GEOMETRY_ID; }
};

/// Per-triangle data the scan needs: CCW unit normal and whether the mesh also holds the same
/// triangle wound the other way (a two-sided surface, as in the Willow Garage mesh), whose
/// facing Embree reports arbitrarily and so says nothing about inside/outside.
struct TriangleInfo {
  std::vector<Eigen::Vector3f> normal;
  std::vector<char> two_sided;

  explicit TriangleInfo(const TriangleMesh& mesh) {
    const std::size_t n = mesh.triangles.size();
    normal.resize(n);
    two_sided.assign(n, 0);
    struct KeyHash {
      std::size_t operator()(const std::array<int, 3>& k) const {
        return std::hash<long long>()((static_cast<long long>(k[0]) * 73856093LL) ^
                                      (static_cast<long long>(k[1]) * 19349663LL) ^
                                      (static_cast<long long>(k[2]) * 83492791LL));
      }
    };
    // A winding is identified by its rotation starting at the smallest index.
    const auto key = [](int a, int b, int c) {
      if (b < a && b < c) return std::array<int, 3>{b, c, a};
      if (c < a && c < b) return std::array<int, 3>{c, a, b};
      return std::array<int, 3>{a, b, c};
    };
    std::unordered_set<std::array<int, 3>, KeyHash> windings;
    windings.reserve(2 * n);
    for (const auto& t : mesh.triangles) windings.insert(key(t[0], t[1], t[2]));
    for (std::size_t i = 0; i < n; ++i) {
      const auto& t = mesh.triangles[i];
      const Eigen::Vector3f& a = mesh.vertices[t[0]];
      normal[i] = (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a).normalized();
      two_sided[i] = windings.count(key(t[0], t[2], t[1])) ? 1 : 0;
    }
  }
};

Hit trace(RTCScene scene, const Eigen::Vector3f& origin, const Eigen::Vector3f& direction,
          float tnear, float tfar) {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh = detail::make_ray_hit(origin, direction, tnear, tfar);
  rtcIntersect1(scene, &context, &rh);
  Hit hit;
  if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
    hit.t = rh.ray.tfar;
    hit.triangle = rh.hit.primID;
  }
  return hit;
}

class CellScanner {
 public:
  CellScanner(const Map& map, const FreeSpaceOptions& options)
      : scene_(map.scene()), info_(map.mesh()), options_(options), bounds_(map.bounds()) {
    const double span = options.max_height - options.min_height;
    const int n_heights = span > 0 ? std::max(2, static_cast<int>(std::ceil(span / 0.4)) + 1) : 1;
    for (int i = 0; i < n_heights; ++i)
      heights_.push_back(static_cast<float>(options.min_height +
                                            (n_heights > 1 ? span * i / (n_heights - 1) : 0.0)));
    for (int j = 0; j < options.clearance_rays; ++j) {
      // Axis directions included: they measure the margin to axis-aligned walls exactly.
      const double a = 2.0 * M_PI * j / options.clearance_rays;
      horizontal_.emplace_back(static_cast<float>(std::cos(a)), static_cast<float>(std::sin(a)),
                               0.f);
    }
    z_top_ = bounds_.max().z() + 1.f;
    column_length_ = bounds_.max().z() - bounds_.min().z() + 2.f;
  }

  /// Floor height of a free cell centred at (x, y), or NaN when the cell is not free.
  float scan(float x, float y) const {
    // Walk down the column from above the map, recording every surface (docs/filter.md §2: a floor
    // has something or nothing above it, but no surface between it and the camera's top).
    struct ColumnHit {
      float z;
      unsigned triangle;
    };
    ColumnHit column[kMaxColumnHits];
    int n_hits = 0;
    const Eigen::Vector3f top(x, y, z_top_), down(0.f, 0.f, -1.f);
    float tnear = 0.f;
    while (n_hits < kMaxColumnHits) {
      const Hit h = trace(scene_, top, down, tnear, column_length_);
      if (!h.hit()) break;
      column[n_hits++] = {z_top_ - h.t, h.triangle};
      tnear = h.t + kColumnStep;
    }
    for (int k = 0; k < n_hits; ++k) {
      const ColumnHit& floor = column[k];
      // Either winding: two-sided meshes (Willow Garage) report either twin of the floor.
      if (std::abs(info_.normal[floor.triangle].z()) < kHorizontalNz) continue;
      const float above = k > 0 ? column[k - 1].z : std::numeric_limits<float>::infinity();
      if (above < floor.z + heights_.back() + kHeadroom) continue;  // Ceiling or an object too low.
      // Open sky: the camera must still be within the building's height (no cells on the roof
      // or on top of the outer walls of a ceiling-less model).
      if (k == 0 && floor.z + heights_.front() > bounds_.max().z()) continue;
      if (free_above(x, y, floor, k > 0 ? &column[k - 1] : nullptr)) return floor.z;
    }
    return std::numeric_limits<float>::quiet_NaN();
  }

 private:
  template <typename ColumnHit>
  bool free_above(float x, float y, const ColumnHit& floor, const ColumnHit* ceiling) const {
    // The floor must extend flat around the cell: no wall tops or table edges.
    const float probe = kProbeFraction * static_cast<float>(options_.wall_margin);
    const float probe_z = floor.z + heights_.front();
    const float drop = static_cast<float>(options_.max_floor_drop);
    const float offsets[4][2] = {{probe, 0.f}, {-probe, 0.f}, {0.f, probe}, {0.f, -probe}};
    for (const auto& o : offsets) {
      const Hit h = trace(scene_, {x + o[0], y + o[1], probe_z}, {0.f, 0.f, -1.f}, 0.f, drop);
      if (!h.hit() || std::abs(probe_z - h.t - floor.z) > kFloorStep) return false;
    }

    // Inside-a-solid vote over one-sided surfaces: seen from inside a closed, outward-wound solid
    // every surface shows its back. The ceiling and the horizontal rays vote; the floor does not
    // (a solid standing on the floor, like a pillar without a bottom face, shows the floor's
    // front).
    int back = 0, front = 0;
    const auto vote = [&](unsigned triangle, const Eigen::Vector3f& direction) {
      if (info_.two_sided[triangle]) return;
      (info_.normal[triangle].dot(direction) > 0.f ? back : front)++;
    };
    if (ceiling) vote(ceiling->triangle, {0.f, 0.f, 1.f});

    const float margin = static_cast<float>(options_.wall_margin);
    const float range = std::max(margin, kInsideProbeRange);
    for (std::size_t i = 0; i < heights_.size(); ++i) {
      const Eigen::Vector3f camera(x, y, floor.z + heights_[i]);
      for (const auto& d : horizontal_) {
        // Only the first height traces far enough to vote; the others just need the margin.
        const Hit h = trace(scene_, camera, d, 0.f, i == 0 ? range : margin);
        if (!h.hit()) continue;
        if (h.t < margin) return false;
        vote(h.triangle, d);
      }
    }
    return !(front == 0 && back >= kInsideMinVotes);
  }

  RTCScene scene_;
  TriangleInfo info_;
  FreeSpaceOptions options_;
  Eigen::AlignedBox3f bounds_;
  std::vector<float> heights_;
  std::vector<Eigen::Vector3f> horizontal_;
  float z_top_ = 0.f;
  float column_length_ = 0.f;
};

}  // namespace

FreeSpace::FreeSpace(const Map& map, const FreeSpaceOptions& options) : options_(options) {
  if (!(options.cell_size > 0.0))
    throw std::invalid_argument("FreeSpace: cell_size must be positive");
  if (!(options.min_height >= 0.0) || !(options.max_height >= options.min_height))
    throw std::invalid_argument("FreeSpace: need 0 <= min_height <= max_height");
  if (!(options.wall_margin >= 0.0))
    throw std::invalid_argument("FreeSpace: wall_margin must be >= 0");
  if (options.clearance_rays < 1)
    throw std::invalid_argument("FreeSpace: clearance_rays must be >= 1");
  if (!(options.max_floor_drop >= options.min_height))
    throw std::invalid_argument("FreeSpace: max_floor_drop must be at least min_height");

  const Eigen::AlignedBox3f bounds = map.bounds();
  origin_x_ = bounds.min().x();
  origin_y_ = bounds.min().y();
  const double gw = std::ceil((bounds.max().x() - origin_x_) / options.cell_size);
  const double gh = std::ceil((bounds.max().y() - origin_y_) / options.cell_size);
  if (gw * gh > 1e8)
    throw std::invalid_argument("FreeSpace: cell_size too small for the map (over 1e8 cells)");
  grid_w_ = std::max(1, static_cast<int>(gw));
  grid_h_ = std::max(1, static_cast<int>(gh));

  const CellScanner scanner(map, options);
  std::vector<float> floor_z(static_cast<std::size_t>(grid_w_) * grid_h_);
  // Rows in parallel; every cell writes only its own slot, so the result is split-independent.
  parallel_for(static_cast<std::size_t>(grid_h_), 1,
               [&](std::size_t row_begin, std::size_t row_end) {
                 const FlushDenormalsScope flush_denormals;
                 for (std::size_t r = row_begin; r < row_end; ++r) {
                   const float y = static_cast<float>(origin_y_ + (r + 0.5) * options.cell_size);
                   for (int c = 0; c < grid_w_; ++c) {
                     const float x = static_cast<float>(origin_x_ + (c + 0.5) * options.cell_size);
                     floor_z[r * grid_w_ + c] = scanner.scan(x, y);
                   }
                 }
               });

  grid_.assign(floor_z.size(), -1);
  for (int r = 0; r < grid_h_; ++r) {
    for (int c = 0; c < grid_w_; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * grid_w_ + c;
      if (std::isnan(floor_z[i])) continue;
      grid_[i] = static_cast<int>(cells_.size());
      cells_.push_back({origin_x_ + (c + 0.5) * options.cell_size,
                        origin_y_ + (r + 0.5) * options.cell_size,
                        static_cast<double>(floor_z[i])});
    }
  }
}

double FreeSpace::area() const {
  return static_cast<double>(cells_.size()) * options_.cell_size * options_.cell_size;
}

FreeCell FreeSpace::sample(RandomStream& rng) const {
  if (cells_.empty()) throw std::invalid_argument("FreeSpace::sample: no free space");
  const std::size_t n = cells_.size();
  const std::size_t i =
      std::min(n - 1, static_cast<std::size_t>(rng.uniform() * static_cast<double>(n)));
  FreeCell cell = cells_[i];
  cell.x += (rng.uniform() - 0.5) * options_.cell_size;
  cell.y += (rng.uniform() - 0.5) * options_.cell_size;
  return cell;
}

bool FreeSpace::contains(double x, double y) const { return !std::isnan(floor_at(x, y)); }

double FreeSpace::floor_at(double x, double y) const {
  const double fc = std::floor((x - origin_x_) / options_.cell_size);
  const double fr = std::floor((y - origin_y_) / options_.cell_size);
  if (!(fc >= 0 && fc < grid_w_ && fr >= 0 && fr < grid_h_))
    return std::numeric_limits<double>::quiet_NaN();
  const int index = grid_[static_cast<std::size_t>(fr) * grid_w_ + static_cast<std::size_t>(fc)];
  return index < 0 ? std::numeric_limits<double>::quiet_NaN() : cells_[index].floor_z;
}

}  // namespace raymcl
