#include "furniture_boxes.hpp"

#include <array>
#include <cmath>
#include <stdexcept>

#include "box_list_io.hpp"

namespace raymcl::sim {

namespace {

constexpr float kCornerTolerance = 1e-3f;  // 1 mm: PLY floats of the extruder's exact corners.
constexpr int kBoxTriangles = 12;
constexpr float kOnFloor = 0.02f;  // The floor is within 2 cm of the box's bottom.
constexpr float kProbe = 0.05f;    // Probes start this far outside the box.

/// One of the box's own faces: on its corners and facing out of it (a neighbour's face on the
/// same plane faces into it).
bool on_box(const TriangleMesh& mesh, const Eigen::Vector3i& tri, const Eigen::AlignedBox3f& box);

bool on_corner(const Eigen::Vector3f& v, const Eigen::AlignedBox3f& box) {
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3f corner((c & 1) ? box.max().x() : box.min().x(),
                                 (c & 2) ? box.max().y() : box.min().y(),
                                 (c & 4) ? box.max().z() : box.min().z());
    if ((v - corner).cwiseAbs().maxCoeff() <= kCornerTolerance) return true;
  }
  return false;
}

/// Probes just outside the middle of each side find a floor at the box's bottom beside one of
/// them, and a probe up from the middle of its top finds nothing resting on it or right above it
/// (a ceiling, a television on a cabinet).
bool stands_free_on_floor(const Map& map, const Eigen::AlignedBox3f& box) {
  const Eigen::Vector3f c = box.center();
  const float hx = 0.5f * box.sizes().x() + kProbe, hy = 0.5f * box.sizes().y() + kProbe;
  const std::array<Eigen::Vector2f, 4> sides{
      Eigen::Vector2f(c.x() + hx, c.y()), Eigen::Vector2f(c.x() - hx, c.y()),
      Eigen::Vector2f(c.x(), c.y() + hy), Eigen::Vector2f(c.x(), c.y() - hy)};
  bool floor = false;
  for (const Eigen::Vector2f& s : sides) {
    const float down = map.cast_ray({s.x(), s.y(), box.min().z() + kProbe}, {0.f, 0.f, -1.f}, 1.f);
    if (std::abs(down - kProbe) <= kOnFloor) floor = true;
  }
  const float up =
      map.cast_ray({c.x(), c.y(), box.max().z() + 0.5f * kOnFloor}, {0.f, 0.f, 1.f}, 1.f);
  return floor && up > kProbe;
}

bool on_box(const TriangleMesh& mesh, const Eigen::Vector3i& tri, const Eigen::AlignedBox3f& box) {
  const Eigen::Vector3f& a = mesh.vertices[tri[0]];
  const Eigen::Vector3f& b = mesh.vertices[tri[1]];
  const Eigen::Vector3f& c = mesh.vertices[tri[2]];
  if (!on_corner(a, box) || !on_corner(b, box) || !on_corner(c, box)) return false;
  const Eigen::Vector3f normal = (b - a).cross(c - a);
  return normal.dot((a + b + c) / 3.f - box.center()) > 0.f;
}

}  // namespace

std::vector<FurnitureBox> find_furniture_boxes(const Map& map, const std::string& list_path,
                                               double max_height_m) {
  const std::vector<map_tool::NamedBox> list = map_tool::read_box_list(list_path);
  const TriangleMesh& mesh = map.mesh();
  std::vector<FurnitureBox> boxes;
  for (std::size_t i = 0; i < list.size(); ++i) {
    FurnitureBox b;
    b.name = list[i].name;
    b.box = list[i].box;
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
      if (on_box(mesh, mesh.triangles[t], b.box)) b.triangles.push_back(t);
    if (static_cast<int>(b.triangles.size()) < kBoxTriangles)
      throw std::runtime_error(list_path + ": box '" + b.name + "' (boxes[" + std::to_string(i) +
                               "]) is not in the map mesh (" + std::to_string(b.triangles.size()) +
                               " of its 12 triangles found): give the box list the map was "
                               "extruded with (--move-furniture)");
    if (!mesh.colors.empty()) b.colour = mesh.colors[mesh.triangles[b.triangles.front()][0]];
    b.movable = b.box.sizes().z() <= max_height_m && stands_free_on_floor(map, b.box);
    boxes.push_back(std::move(b));
  }
  // Stacks (a sofa's back on its seat, a television on its cabinet) stay as they are: neither the
  // box on top nor the one under it moves.
  for (FurnitureBox& upper : boxes)
    for (FurnitureBox& lower : boxes) {
      const bool overlap =
          upper.box.min().x() < lower.box.max().x() && lower.box.min().x() < upper.box.max().x() &&
          upper.box.min().y() < lower.box.max().y() && lower.box.min().y() < upper.box.max().y();
      if (&upper != &lower && overlap &&
          std::abs(upper.box.min().z() - lower.box.max().z()) <= kOnFloor)
        upper.movable = lower.movable = false;
    }
  return boxes;
}

TriangleMesh without_triangles(const TriangleMesh& mesh, const std::vector<char>& drop) {
  TriangleMesh out;
  out.vertices = mesh.vertices;
  out.colors = mesh.colors;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    if (!drop[t]) out.triangles.push_back(mesh.triangles[t]);
  return out;
}

}  // namespace raymcl::sim
