// Tests for the occupancy-grid extruder and the box helpers (raymcl/mesh_builder.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>

#include "raymcl/map.hpp"
#include "raymcl/mesh_builder.hpp"

namespace raymcl {
namespace {

constexpr auto kOcc = OccupancyGrid::kOccupied;
constexpr auto kFree = OccupancyGrid::kFree;
constexpr auto kUnk = OccupancyGrid::kUnknown;

ExtrudeOptions walls_only() {
  ExtrudeOptions o;
  o.floor = o.ceiling = o.wall_tops = false;
  return o;
}

Eigen::Vector3f tri_normal(const TriangleMesh& m, std::size_t t) {
  const auto& tri = m.triangles[t];
  return (m.vertices[tri[1]] - m.vertices[tri[0]])
      .cross(m.vertices[tri[2]] - m.vertices[tri[0]])
      .normalized();
}

double tri_area(const TriangleMesh& m, std::size_t t) {
  const auto& tri = m.triangles[t];
  return 0.5 * (m.vertices[tri[1]] - m.vertices[tri[0]])
                   .cross(m.vertices[tri[2]] - m.vertices[tri[0]])
                   .norm();
}

Eigen::AlignedBox3f bounds_of(const TriangleMesh& m) {
  Eigen::AlignedBox3f box;
  for (const auto& v : m.vertices) box.extend(v);
  return box;
}

// Area of the triangles whose normal is close to `n`.
double area_facing(const TriangleMesh& m, const Eigen::Vector3f& n) {
  double area = 0.0;
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    if (tri_normal(m, t).dot(n) > 0.999f) area += tri_area(m, t);
  return area;
}

// Brute-force ray casting (Möller–Trumbore, both sides), independent of Embree, so the geometry
// is checked on its own: distance to the first hit and that triangle's geometric normal.
struct Hit {
  float t = std::numeric_limits<float>::infinity();
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();
};
Hit cast(const TriangleMesh& m, const Eigen::Vector3f& o, const Eigen::Vector3f& d) {
  Hit hit;
  for (std::size_t i = 0; i < m.triangles.size(); ++i) {
    const auto& tri = m.triangles[i];
    const Eigen::Vector3f a = m.vertices[tri[0]], e1 = m.vertices[tri[1]] - a,
                          e2 = m.vertices[tri[2]] - a;
    const Eigen::Vector3f p = d.cross(e2);
    const float det = e1.dot(p);
    if (std::abs(det) < 1e-12f) continue;
    const Eigen::Vector3f s = o - a;
    const float u = s.dot(p) / det;
    if (u < -1e-6f || u > 1 + 1e-6f) continue;
    const Eigen::Vector3f q = s.cross(e1);
    const float v = d.dot(q) / det;
    if (v < -1e-6f || u + v > 1 + 1e-6f) continue;
    const float t = e2.dot(q) / det;
    if (t > 1e-6f && t < hit.t) {
      hit.t = t;
      hit.normal = e1.cross(e2).normalized();
    }
  }
  return hit;
}

// A 5×5 grid: occupied border, 3×3 free inside with an occupied centre pillar. 1 m cells.
OccupancyGrid room_with_pillar() {
  auto g = OccupancyGrid::filled(5, 5, 1.0, kOcc);
  g.fill(1, 1, 4, 4, kFree);
  g.at(2, 2) = kOcc;
  return g;
}

// An 8×8 grid of 0.5 m cells, solid except an L-shaped corridor two cells wide:
// x cells 1..6 at y cells 1..2, and x cells 1..2 at y cells 1..6.
OccupancyGrid l_corridor() {
  auto g = OccupancyGrid::filled(8, 8, 0.5, kOcc);
  g.fill(1, 1, 7, 3, kFree);
  g.fill(1, 1, 3, 7, kFree);
  return g;
}

TEST(OccupancyGrid, FilledAndFill) {
  auto g = OccupancyGrid::filled(4, 3, 0.1, kUnk);
  EXPECT_EQ(g.cells.size(), 12u);
  g.fill(-5, 1, 2, 99, kFree);  // clipped to x 0..1, y 1..2
  EXPECT_EQ(g.at(0, 0), kUnk);
  EXPECT_EQ(g.at(1, 2), kFree);
  EXPECT_EQ(g.at(2, 2), kUnk);
  EXPECT_TRUE(g.inside(3, 2));
  EXPECT_FALSE(g.inside(4, 0));
  EXPECT_THROW(OccupancyGrid::filled(0, 3, 0.1, kUnk), std::invalid_argument);
}

TEST(ExtrudeOccupancyGrid, EmbreeSeesWallsAtAnalyticDistanceFacingTheCamera) {
  // The real ray caster on the L corridor, placed off the origin as a real map would be.
  auto g = l_corridor();
  g.origin = {-12.35, 40.8};
  const Map map(extrude_occupancy_grid(g));
  const Eigen::Vector3f o(-12.35f + 0.75f, 40.8f + 0.75f, 1.4f);
  struct Case {
    Eigen::Vector3f dir;
    float distance;
  };
  const Case cases[] = {
      {{1, 0, 0}, 2.75f},
      {{0, 1, 0}, 2.75f},
      {{-1, 0, 0}, 0.25f},
      {{0, -1, 0}, 0.25f},
      {{0, 0, -1}, 1.4f},
      {{0, 0, 1}, 1.1f},
      {Eigen::Vector3f(1, 0, -1).normalized(), 1.4f * std::numbers::sqrt2_v<float>}};
  for (const auto& c : cases) {
    Eigen::Vector3f n;
    EXPECT_NEAR(map.cast_ray(o, c.dir, 100.0f, &n), c.distance, 1e-4) << c.dir.transpose();
    EXPECT_LT(n.dot(c.dir), -0.7f) << c.dir.transpose();
  }
  // Closed: random rays from free space all hit a front face within the corridor.
  std::mt19937 rng(3);
  std::normal_distribution<float> gauss(0.0f, 1.0f);
  int front = 0;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3f d = Eigen::Vector3f(gauss(rng), gauss(rng), gauss(rng)).normalized();
    Eigen::Vector3f n;
    const float t = map.cast_ray(o, d, 100.0f, &n);
    ASSERT_LT(t, 4.5f) << d.transpose();
    front += n.dot(d) < 0.0f;
  }
  EXPECT_EQ(front, 2000);
}

TEST(ExtrudeOccupancyGrid, RoomWithPillarTriangleCounts) {
  const auto g = room_with_pillar();
  // Walls: 4 outer runs + 4 inner runs of the border + 4 pillar faces = 12 quads.
  EXPECT_EQ(extrude_occupancy_grid(g, walls_only()).triangles.size(), 24u);
  ExtrudeOptions with_floor = walls_only();
  with_floor.floor = true;
  // The free ring around the pillar: greedy rectangles 3×1, 1×2, 1×2, 1×1.
  EXPECT_EQ(extrude_occupancy_grid(g, with_floor).triangles.size(), 24u + 8u);
  ExtrudeOptions with_tops = walls_only();
  with_tops.wall_tops = true;
  // Border ring: 5×1, 1×4, 1×4, 3×1, plus the pillar 1×1.
  EXPECT_EQ(extrude_occupancy_grid(g, with_tops).triangles.size(), 24u + 10u);
  const auto all = extrude_occupancy_grid(g);
  EXPECT_EQ(all.triangles.size(), 24u + 8u + 8u + 10u);
  EXPECT_EQ(all.colors.size(), all.vertices.size());
  EXPECT_EQ(all.degenerate_dropped, 0u);

  const auto box = bounds_of(all);
  EXPECT_TRUE(box.min().isApprox(Eigen::Vector3f(0, 0, 0)));
  EXPECT_TRUE(box.max().isApprox(Eigen::Vector3f(5, 5, 2.5f)));
  // Floor and ceiling cover exactly the 8 free cells; wall tops the 17 occupied ones.
  EXPECT_NEAR(area_facing(all, Eigen::Vector3f::UnitZ()), 8.0 + 17.0, 1e-5);
  EXPECT_NEAR(area_facing(all, -Eigen::Vector3f::UnitZ()), 8.0, 1e-5);
  // Walls facing +x: the outer east face (5 m), the room's west wall (3 m), the pillar (1 m).
  EXPECT_NEAR(area_facing(all, Eigen::Vector3f::UnitX()), (5 + 3 + 1) * 2.5, 1e-4);
}

TEST(ExtrudeOccupancyGrid, RaysFromInsideHitWallsAtAnalyticDistanceFacingThem) {
  const auto m = extrude_occupancy_grid(room_with_pillar());
  const Eigen::Vector3f o(1.5f, 1.5f, 1.2f);  // free cell (1, 1)
  struct Case {
    Eigen::Vector3f dir;
    float distance;
  };
  const Case cases[] = {{{1, 0, 0}, 2.5f},   // east inner wall at x = 4
                        {{-1, 0, 0}, 0.5f},  // west inner wall at x = 1
                        {{0, 1, 0}, 2.5f},   // north inner wall at y = 4
                        {{0, -1, 0}, 0.5f},  // south inner wall at y = 1
                        {{0, 0, -1}, 1.2f},  // floor
                        {{0, 0, 1}, 1.3f},   // ceiling at 2.5
                        {Eigen::Vector3f(1, 1, 0).normalized(),
                         0.5f * std::numbers::sqrt2_v<float>}};  // pillar corner
  for (const auto& c : cases) {
    const Hit h = cast(m, o, c.dir);
    EXPECT_NEAR(h.t, c.distance, 1e-5) << c.dir.transpose();
    EXPECT_LT(h.normal.dot(c.dir), -0.7f)
        << "face must point back at the camera: " << c.dir.transpose();
  }
}

TEST(ExtrudeOccupancyGrid, ClosedFromInsideInEveryDirection) {
  // From free space, every ray hits a face that points towards it: no holes, no inverted faces.
  const auto m = extrude_occupancy_grid(l_corridor());
  std::mt19937 rng(7);
  std::normal_distribution<float> n(0.0f, 1.0f);
  const Eigen::Vector3f origins[] = {{0.75f, 0.75f, 1.0f}, {3.1f, 1.2f, 0.3f}, {1.2f, 3.3f, 2.2f}};
  for (const auto& o : origins) {
    for (int i = 0; i < 300; ++i) {
      const Eigen::Vector3f d = Eigen::Vector3f(n(rng), n(rng), n(rng)).normalized();
      const Hit h = cast(m, o, d);
      ASSERT_TRUE(std::isfinite(h.t)) << "ray escaped: " << d.transpose();
      ASSERT_LT(h.t, 4.5f);
      ASSERT_LT(h.normal.dot(d), 0.0f) << d.transpose();
    }
  }
}

TEST(ExtrudeOccupancyGrid, LCorridorGeometry) {
  const auto g = l_corridor();
  const auto m = extrude_occupancy_grid(g);
  // Along the horizontal leg to its end wall at x = 7 cells = 3.5 m, up the vertical leg to 3.5 m.
  EXPECT_NEAR(cast(m, {0.75f, 0.75f, 1.0f}, {1, 0, 0}).t, 2.75f, 1e-5);
  EXPECT_NEAR(cast(m, {0.75f, 0.75f, 1.0f}, {0, 1, 0}).t, 2.75f, 1e-5);
  // Across the legs: the inner corner of the L at (1.5, 1.5).
  EXPECT_NEAR(cast(m, {2.0f, 1.25f, 1.0f}, {0, 1, 0}).t, 0.25f, 1e-5);
  EXPECT_NEAR(cast(m, {1.25f, 2.0f, 1.0f}, {1, 0, 0}).t, 0.25f, 1e-5);
  // 20 free cells of 0.25 m².
  EXPECT_NEAR(area_facing(m, -Eigen::Vector3f::UnitZ()), 20 * 0.25, 1e-5);
  // Walls facing free space: perimeter of the L (6+2+4+4+2+6 cells = 24 × 0.5 m).
  const ExtrudeOptions w = walls_only();
  const auto walls = extrude_occupancy_grid(g, w);
  double inner = 0.0;
  for (std::size_t t = 0; t < walls.triangles.size(); ++t) {
    const auto& tri = walls.triangles[t];
    const Eigen::Vector3f c =
        (walls.vertices[tri[0]] + walls.vertices[tri[1]] + walls.vertices[tri[2]]) / 3;
    const Eigen::Vector3f front = c + 0.01f * tri_normal(walls, t);
    if (front.x() > 0 && front.y() > 0 && front.x() < 4 && front.y() < 4)
      inner += tri_area(walls, t);
  }
  EXPECT_NEAR(inner, 12.0 * 2.5, 1e-4);
  // 6 inner runs + 4 outer runs.
  EXPECT_EQ(walls.triangles.size(), 20u);
}

TEST(ExtrudeOccupancyGrid, WallRunsMergeIntoConstantTriangles) {
  // A free 14×3 grid with a 1-cell-thick wall of n cells in the middle row.
  auto run = [](int n) {
    auto g = OccupancyGrid::filled(n + 4, 3, 0.05, kFree);
    g.fill(2, 1, 2 + n, 2, kOcc);
    return g;
  };
  for (int n : {1, 3, 10, 200}) {
    // 2 long faces + 2 end faces.
    EXPECT_EQ(extrude_occupancy_grid(run(n), walls_only()).triangles.size(), 8u) << n;
    // + 1 top + floor and ceiling of 4 rectangles each around the wall.
    EXPECT_EQ(extrude_occupancy_grid(run(n)).triangles.size(), 8u + 2u + 8u + 8u) << n;
  }
  // A thick block merges too: 10×6 occupied cells are one closed box without a bottom.
  auto g = OccupancyGrid::filled(10, 6, 0.1, kOcc);
  ExtrudeOptions o;
  o.floor = o.ceiling = false;
  EXPECT_EQ(extrude_occupancy_grid(g, o).triangles.size(), 10u);
}

TEST(ExtrudeOccupancyGrid, UnknownCells) {
  // A 2×2 free room, walled, surrounded by unknown: 8×8 grid.
  auto g = OccupancyGrid::filled(8, 8, 1.0, kUnk);
  g.fill(2, 2, 6, 6, kOcc);
  g.fill(3, 3, 5, 5, kFree);
  ExtrudeOptions o = walls_only();
  // Inner 4 and outer 4 runs; the unknown gets neither floor nor walls.
  EXPECT_EQ(extrude_occupancy_grid(g, o).triangles.size(), 16u);
  o.floor = true;
  EXPECT_EQ(extrude_occupancy_grid(g, o).triangles.size(), 18u);
  // Unknown as solid: the wall ring merges with it, only the 4 inner faces remain.
  o = walls_only();
  o.unknown_is_occupied = true;
  EXPECT_EQ(extrude_occupancy_grid(g, o).triangles.size(), 8u);
  // Free cells at the grid's edge get a wall there when the outside is solid.
  auto open = OccupancyGrid::filled(3, 2, 1.0, kFree);
  EXPECT_EQ(extrude_occupancy_grid(open, o).triangles.size(), 8u);
  const auto m = extrude_occupancy_grid(open, o);
  EXPECT_NEAR(cast(m, {0.5f, 0.5f, 1.0f}, {-1, 0, 0}).t, 0.5f, 1e-5);
  EXPECT_GT(cast(m, {0.5f, 0.5f, 1.0f}, {-1, 0, 0}).normal.x(), 0.99f);
  EXPECT_TRUE(extrude_occupancy_grid(OccupancyGrid::filled(3, 3, 1.0, kUnk)).triangles.empty());
}

TEST(ExtrudeOccupancyGrid, OriginYawHeightAndFloorZ) {
  auto g = l_corridor();
  g.origin = {10.0, -5.0};
  ExtrudeOptions o;
  o.wall_height = 3.0;
  o.floor_z = -0.5;
  auto box = bounds_of(extrude_occupancy_grid(g, o));
  EXPECT_TRUE(box.min().isApprox(Eigen::Vector3f(10, -5, -0.5f)));
  EXPECT_TRUE(box.max().isApprox(Eigen::Vector3f(14, -1, 2.5f)));
  // Rotated by +90°: grid +x becomes map +y.
  g.origin_yaw = std::numbers::pi / 2;
  const auto m = extrude_occupancy_grid(g, o);
  box = bounds_of(m);
  EXPECT_NEAR(box.min().x(), 6.0f, 1e-5);
  EXPECT_NEAR(box.max().x(), 10.0f, 1e-5);
  EXPECT_NEAR(box.min().y(), -5.0f, 1e-5);
  EXPECT_NEAR(box.max().y(), -1.0f, 1e-5);
  // Grid cell (1, 1) centre (0.75, 0.75) maps to (10 - 0.75, -5 + 0.75); the horizontal leg
  // (grid +x) now runs along map +y, 2.75 m to its end wall.
  const Hit h = cast(m, {9.25f, -4.25f, 1.0f}, {0, 1, 0});
  EXPECT_NEAR(h.t, 2.75f, 1e-4);
  EXPECT_NEAR(h.normal.y(), -1.0f, 1e-4);
}

TEST(ExtrudeOccupancyGrid, ColoursPerSurfaceOrShared) {
  const auto g = room_with_pillar();
  ExtrudeOptions o;
  const auto coloured = extrude_occupancy_grid(g, o);
  ASSERT_EQ(coloured.colors.size(), coloured.vertices.size());
  for (std::size_t t = 0; t < coloured.triangles.size(); ++t) {
    const Eigen::Vector3f n = tri_normal(coloured, t);
    const auto& c = coloured.colors[coloured.triangles[t][0]];
    if (n.z() < -0.5f) {
      EXPECT_EQ(c, o.ceiling_color);
    } else if (std::abs(n.z()) < 0.5f) {
      EXPECT_EQ(c, o.wall_color);
    }
  }
  o.colors = false;
  const auto plain = extrude_occupancy_grid(g, o);
  EXPECT_TRUE(plain.colors.empty());
  EXPECT_EQ(plain.triangles.size(), coloured.triangles.size());
  EXPECT_LT(plain.vertices.size(), coloured.vertices.size());  // shared across surfaces
  // Grid lines 0..5 at two levels: at most 6·6·2 distinct vertices.
  EXPECT_LE(plain.vertices.size(), 72u);
}

TEST(ExtrudeOccupancyGrid, Deterministic) {
  const auto a = extrude_occupancy_grid(l_corridor());
  const auto b = extrude_occupancy_grid(l_corridor());
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  ASSERT_EQ(a.triangles.size(), b.triangles.size());
  for (std::size_t i = 0; i < a.vertices.size(); ++i) EXPECT_EQ(a.vertices[i], b.vertices[i]);
  for (std::size_t i = 0; i < a.triangles.size(); ++i) EXPECT_EQ(a.triangles[i], b.triangles[i]);
}

TEST(ExtrudeOccupancyGrid, Preconditions) {
  auto g = room_with_pillar();
  g.cells[3] = 50;
  EXPECT_THROW(extrude_occupancy_grid(g), std::invalid_argument);
  g = room_with_pillar();
  g.cells.pop_back();
  EXPECT_THROW(extrude_occupancy_grid(g), std::invalid_argument);
  g = room_with_pillar();
  g.resolution = 0.0;
  EXPECT_THROW(extrude_occupancy_grid(g), std::invalid_argument);
  ExtrudeOptions o;
  o.wall_height = -1.0;
  EXPECT_THROW(extrude_occupancy_grid(room_with_pillar(), o), std::invalid_argument);
  EXPECT_THROW(extrude_occupancy_grid(OccupancyGrid{}), std::invalid_argument);
}

TEST(AddBox, OutwardNormalsAndColours) {
  TriangleMesh m;
  const Eigen::AlignedBox3f box(Eigen::Vector3f(1, 2, 0), Eigen::Vector3f(2.6f, 2.8f, 0.75f));
  add_box(m, box);
  ASSERT_EQ(m.vertices.size(), 8u);
  ASSERT_EQ(m.triangles.size(), 12u);
  ASSERT_EQ(m.colors.size(), 8u);  // an empty mesh gets colours
  EXPECT_EQ(m.colors[0], kBoxColor);
  double area = 0.0;
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const auto& tri = m.triangles[t];
    const Eigen::Vector3f c = (m.vertices[tri[0]] + m.vertices[tri[1]] + m.vertices[tri[2]]) / 3;
    EXPECT_GT(tri_normal(m, t).dot(c - box.center()), 0.0f);
    area += tri_area(m, t);
  }
  EXPECT_NEAR(area, 2 * (1.6 * 0.8 + 1.6 * 0.75 + 0.8 * 0.75), 1e-5);
  // From outside, a ray hits the top face, which faces it.
  const Hit h = cast(m, {1.5f, 2.5f, 2.0f}, {0, 0, -1});
  EXPECT_NEAR(h.t, 1.25f, 1e-5);
  EXPECT_GT(h.normal.z(), 0.99f);

  TriangleMesh plain = make_box_room(box);
  ASSERT_TRUE(plain.colors.empty());
  add_box(plain, box);  // a mesh without colours stays without
  EXPECT_TRUE(plain.colors.empty());
  EXPECT_EQ(plain.triangles.size(), 24u);
  EXPECT_THROW(add_box(m, Eigen::AlignedBox3f(Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(1, 0, 1))),
               std::invalid_argument);
  EXPECT_THROW(add_box(m, Eigen::AlignedBox3f()), std::invalid_argument);  // empty box
}

TEST(MakeBoxRoom, InwardNormals) {
  const auto m =
      make_box_room(Eigen::AlignedBox3f(Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(6, 5, 2.5f)));
  ASSERT_EQ(m.triangles.size(), 12u);
  const Eigen::Vector3f o(1, 1, 1.4f);
  EXPECT_NEAR(cast(m, o, {1, 0, 0}).t, 5.0f, 1e-5);
  EXPECT_NEAR(cast(m, o, {0, 0, -1}).t, 1.4f, 1e-5);
  for (const Eigen::Vector3f& d : {Eigen::Vector3f(1, 0, 0), Eigen::Vector3f(0, -1, 0),
                                   Eigen::Vector3f(0, 0, 1), Eigen::Vector3f(0, 0, -1)})
    EXPECT_LT(cast(m, o, d).normal.dot(d), -0.99f);
}

}  // namespace
}  // namespace raymcl
