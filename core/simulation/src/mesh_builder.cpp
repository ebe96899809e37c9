#include "raymcl/mesh_builder.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace raymcl {

using Rgb = Eigen::Matrix<std::uint8_t, 3, 1>;

OccupancyGrid OccupancyGrid::filled(int width, int height, double resolution, std::int8_t value) {
  if (width <= 0 || height <= 0)
    throw std::invalid_argument("OccupancyGrid: size must be positive");
  OccupancyGrid grid;
  grid.width = width;
  grid.height = height;
  grid.resolution = resolution;
  grid.cells.assign(static_cast<std::size_t>(width) * height, value);
  return grid;
}

void OccupancyGrid::fill(int x0, int y0, int x1, int y1, std::int8_t value) {
  for (int y = std::max(y0, 0); y < std::min(y1, height); ++y)
    for (int x = std::max(x0, 0); x < std::min(x1, width); ++x) at(x, y) = value;
}

namespace {

// Appends quads to a mesh, choosing the winding so the face normal agrees with `normal`
// (robust against mistakes in hand-written corner orders).
void add_quad(TriangleMesh& mesh, const int (&corner)[4], const Eigen::Vector3f& normal) {
  const auto& v = mesh.vertices;
  const Eigen::Vector3f n = (v[corner[1]] - v[corner[0]]).cross(v[corner[2]] - v[corner[0]]);
  if (n.dot(normal) >= 0.0f) {
    mesh.triangles.emplace_back(corner[0], corner[1], corner[2]);
    mesh.triangles.emplace_back(corner[0], corner[2], corner[3]);
  } else {
    mesh.triangles.emplace_back(corner[0], corner[2], corner[1]);
    mesh.triangles.emplace_back(corner[0], corner[3], corner[2]);
  }
}

void check_box(const Eigen::AlignedBox3f& box, const char* who) {
  if (!(box.min().array() < box.max().array()).all() || !box.min().allFinite() ||
      !box.max().allFinite())
    throw std::invalid_argument(std::string(who) + ": box must have min < max on every axis");
}

// Corner c of a box: bit 0 selects max x, bit 1 max y, bit 2 max z.
Eigen::Vector3f box_corner(const Eigen::AlignedBox3f& box, int c) {
  return {(c & 1) ? box.max().x() : box.min().x(), (c & 2) ? box.max().y() : box.min().y(),
          (c & 4) ? box.max().z() : box.min().z()};
}

// The six faces of a box as cycles of corner indices, with their outward normals.
struct BoxFace {
  int corners[4];
  Eigen::Vector3f outward;
};
const BoxFace kBoxFaces[6] = {
    {{0, 2, 6, 4}, -Eigen::Vector3f::UnitX()}, {{1, 3, 7, 5}, Eigen::Vector3f::UnitX()},
    {{0, 1, 5, 4}, -Eigen::Vector3f::UnitY()}, {{2, 3, 7, 6}, Eigen::Vector3f::UnitY()},
    {{0, 1, 3, 2}, -Eigen::Vector3f::UnitZ()}, {{4, 5, 7, 6}, Eigen::Vector3f::UnitZ()}};

void append_box(TriangleMesh& mesh, const Eigen::AlignedBox3f& box, bool outward) {
  const int base = static_cast<int>(mesh.vertices.size());
  for (int c = 0; c < 8; ++c) mesh.vertices.push_back(box_corner(box, c));
  for (const BoxFace& face : kBoxFaces) {
    const int corner[4] = {base + face.corners[0], base + face.corners[1], base + face.corners[2],
                           base + face.corners[3]};
    add_quad(mesh, corner, outward ? face.outward : Eigen::Vector3f(-face.outward));
  }
}

// Builds the extruded mesh; vertices live on grid lines (X, Y) at the floor or the top level,
// and are shared between faces of the same surface kind.
class Extruder {
 public:
  enum Kind { kFloorKind = 0, kWallKind = 1, kCeilingKind = 2, kTopKind = 3 };

  Extruder(const OccupancyGrid& grid, const ExtrudeOptions& options)
      : grid_(grid), options_(options) {
    cos_yaw_ = std::cos(grid.origin_yaw);
    sin_yaw_ = std::sin(grid.origin_yaw);
  }

  TriangleMesh run() {
    if (options_.floor)
      rectangles([&](int x, int y) { return is_free(x, y); }, kFloorKind, 0, 1.0f);
    if (options_.ceiling)
      rectangles([&](int x, int y) { return is_free(x, y); }, kCeilingKind, 1, -1.0f);
    if (options_.wall_tops)
      rectangles([&](int x, int y) { return is_solid(x, y); }, kTopKind, 1, 1.0f);
    walls_along_y();
    walls_along_x();
    return std::move(mesh_);
  }

 private:
  // Solid: an occupied column. Outside the grid counts as unknown.
  bool is_solid(int x, int y) const {
    if (!grid_.inside(x, y)) return options_.unknown_is_occupied;
    const auto v = grid_.at(x, y);
    return v == OccupancyGrid::kOccupied ||
           (options_.unknown_is_occupied && v == OccupancyGrid::kUnknown);
  }
  bool is_free(int x, int y) const {
    return grid_.inside(x, y) && grid_.at(x, y) == OccupancyGrid::kFree;
  }

  int vertex(int gx, int gy, int level, Kind kind) {
    const int k = options_.colors ? kind : 0;
    const std::uint64_t w = static_cast<std::uint64_t>(grid_.width) + 1;
    const std::uint64_t h = static_cast<std::uint64_t>(grid_.height) + 1;
    const std::uint64_t key = ((static_cast<std::uint64_t>(k) * 2 + level) * h + gy) * w + gx;
    const auto [it, inserted] = index_.try_emplace(key, static_cast<int>(mesh_.vertices.size()));
    if (inserted) {
      // Double precision up to the final rounding so equal grid lines give bit-equal floats.
      const double lx = gx * grid_.resolution, ly = gy * grid_.resolution;
      const double x = grid_.origin.x() + cos_yaw_ * lx - sin_yaw_ * ly;
      const double y = grid_.origin.y() + sin_yaw_ * lx + cos_yaw_ * ly;
      const double z = options_.floor_z + (level ? options_.wall_height : 0.0);
      mesh_.vertices.emplace_back(static_cast<float>(x), static_cast<float>(y),
                                  static_cast<float>(z));
      if (options_.colors) mesh_.colors.push_back(color(kind));
    }
    return it->second;
  }

  const Rgb& color(Kind kind) const {
    switch (kind) {
      case kFloorKind:
        return options_.floor_color;
      case kWallKind:
        return options_.wall_color;
      case kCeilingKind:
        return options_.ceiling_color;
      default:
        return options_.top_color;
    }
  }

  // Direction of a grid-frame vector in the map frame (the grid may be rotated by its yaw).
  Eigen::Vector3f map_dir(float dx, float dy, float dz) const {
    return {static_cast<float>(cos_yaw_ * dx - sin_yaw_ * dy),
            static_cast<float>(sin_yaw_ * dx + cos_yaw_ * dy), dz};
  }

  // Greedy meshing: covers the cells where mask(x, y) holds with maximal rectangles, scanning
  // rows bottom-up (widest run first, then as many rows as fit), one quad each.
  template <typename Mask>
  void rectangles(Mask mask, Kind kind, int level, float normal_z) {
    const int w = grid_.width, h = grid_.height;
    std::vector<char> used(static_cast<std::size_t>(w) * h, 0);
    auto open = [&](int x, int y) {
      return mask(x, y) && !used[static_cast<std::size_t>(y) * w + x];
    };
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        if (!open(x, y)) continue;
        int x1 = x + 1;
        while (x1 < w && open(x1, y)) ++x1;
        int y1 = y + 1;
        for (; y1 < h; ++y1) {
          bool row = true;
          for (int i = x; i < x1 && row; ++i) row = open(i, y1);
          if (!row) break;
        }
        for (int j = y; j < y1; ++j)
          for (int i = x; i < x1; ++i) used[static_cast<std::size_t>(j) * w + i] = 1;
        const int corner[4] = {vertex(x, y, level, kind), vertex(x1, y, level, kind),
                               vertex(x1, y1, level, kind), vertex(x, y1, level, kind)};
        add_quad(mesh_, corner, map_dir(0, 0, normal_z));
        x = x1 - 1;
      }
    }
  }

  // One vertical quad on grid line X (or Y) from s0 to s1 along the other axis.
  void wall(bool on_x_line, int line, int s0, int s1, float normal_sign) {
    auto v = [&](int s, int level) {
      return on_x_line ? vertex(line, s, level, kWallKind) : vertex(s, line, level, kWallKind);
    };
    const int corner[4] = {v(s0, 0), v(s1, 0), v(s1, 1), v(s0, 1)};
    add_quad(mesh_, corner, on_x_line ? map_dir(normal_sign, 0, 0) : map_dir(0, normal_sign, 0));
  }

  // Faces on the grid lines X = const between cells (X-1, y) and (X, y), merged along y.
  // side: +1 face points to +x (solid on the left), -1 to -x, 0 no face.
  void walls_along_y() {
    for (int X = 0; X <= grid_.width; ++X) {
      int run_start = 0, run_side = 0;
      for (int y = 0; y <= grid_.height; ++y) {
        int side = 0;
        if (y < grid_.height) {
          const bool left = is_solid(X - 1, y), right = is_solid(X, y);
          side = left == right ? 0 : (left ? 1 : -1);
        }
        if (side != run_side) {
          if (run_side != 0) wall(true, X, run_start, y, static_cast<float>(run_side));
          run_start = y;
          run_side = side;
        }
      }
    }
  }

  // Faces on the grid lines Y = const between cells (x, Y-1) and (x, Y), merged along x.
  void walls_along_x() {
    for (int Y = 0; Y <= grid_.height; ++Y) {
      int run_start = 0, run_side = 0;
      for (int x = 0; x <= grid_.width; ++x) {
        int side = 0;
        if (x < grid_.width) {
          const bool below = is_solid(x, Y - 1), above = is_solid(x, Y);
          side = below == above ? 0 : (below ? 1 : -1);
        }
        if (side != run_side) {
          if (run_side != 0) wall(false, Y, run_start, x, static_cast<float>(run_side));
          run_start = x;
          run_side = side;
        }
      }
    }
  }

  const OccupancyGrid& grid_;
  const ExtrudeOptions& options_;
  double cos_yaw_ = 1.0, sin_yaw_ = 0.0;
  TriangleMesh mesh_;
  std::unordered_map<std::uint64_t, int> index_;
};

}  // namespace

TriangleMesh extrude_occupancy_grid(const OccupancyGrid& grid, const ExtrudeOptions& options) {
  if (grid.width <= 0 || grid.height <= 0)
    throw std::invalid_argument("extrude_occupancy_grid: grid size must be positive");
  if (grid.cells.size() != static_cast<std::size_t>(grid.width) * grid.height)
    throw std::invalid_argument("extrude_occupancy_grid: cells.size() != width * height");
  if (!(grid.resolution > 0.0) || !std::isfinite(grid.resolution))
    throw std::invalid_argument("extrude_occupancy_grid: resolution must be positive");
  if (!grid.origin.allFinite() || !std::isfinite(grid.origin_yaw))
    throw std::invalid_argument("extrude_occupancy_grid: origin must be finite");
  if (!(options.wall_height > 0.0) || !std::isfinite(options.wall_height) ||
      !std::isfinite(options.floor_z))
    throw std::invalid_argument("extrude_occupancy_grid: wall_height must be positive");
  for (const auto v : grid.cells)
    if (v != OccupancyGrid::kFree && v != OccupancyGrid::kOccupied && v != OccupancyGrid::kUnknown)
      throw std::invalid_argument("extrude_occupancy_grid: cell value " + std::to_string(v) +
                                  " is not free (0), occupied (100) or unknown (-1)");
  return Extruder(grid, options).run();
}

void add_box(TriangleMesh& mesh, const Eigen::AlignedBox3f& box, const Rgb& color) {
  check_box(box, "add_box");
  const bool colored = mesh.colors.size() == mesh.vertices.size();
  append_box(mesh, box, /*outward=*/true);
  if (colored) mesh.colors.resize(mesh.vertices.size(), color);
}

TriangleMesh make_box_room(const Eigen::AlignedBox3f& room) {
  check_box(room, "make_box_room");
  TriangleMesh mesh;
  append_box(mesh, room, /*outward=*/false);
  return mesh;
}

}  // namespace raymcl
