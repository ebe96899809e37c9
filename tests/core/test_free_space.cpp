#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>

#include "raymcl/free_space.hpp"
#include "raymcl/mesh_io.hpp"
#include "raymcl/parallel.hpp"
#include "test_support.hpp"

using namespace raymcl;

namespace {

/// Removes the horizontal faces lying at height z (a floor or a ceiling of a box room).
void drop_faces_at_height(TriangleMesh& mesh, float z) {
  std::erase_if(mesh.triangles, [&](const Eigen::Vector3i& t) {
    return mesh.vertices[t[0]].z() == z && mesh.vertices[t[1]].z() == z &&
           mesh.vertices[t[2]].z() == z;
  });
}

std::string willow_path() { return test::shared_data_file("willow_garage.ply"); }

/// Closed, outward-wound axis-aligned box solid [lo, hi] (a pillar, a table top, a thick wall).
TriangleMesh solid_box(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
  // The room helper's faces point inwards; reversing each triangle makes them point outwards.
  TriangleMesh m = test::box_room(hi.x() - lo.x(), hi.y() - lo.y(), hi.z() - lo.z());
  for (auto& v : m.vertices) v += lo;
  for (auto& t : m.triangles) std::swap(t[1], t[2]);
  return m;
}

/// Every triangle also present with the opposite winding (like the Willow Garage mesh).
TriangleMesh two_sided(TriangleMesh m) {
  const auto n = m.triangles.size();
  for (std::size_t i = 0; i < n; ++i)
    m.triangles.push_back({m.triangles[i][0], m.triangles[i][2], m.triangles[i][1]});
  return m;
}

/// Distance in XY from a point to the rectangle [x0, x1]×[y0, y1] (0 inside).
double rect_distance(double x, double y, double x0, double y0, double x1, double y1) {
  const double dx = std::max({x0 - x, 0.0, x - x1}), dy = std::max({y0 - y, 0.0, y - y1});
  return std::hypot(dx, dy);
}

}  // namespace

TEST(FreeSpace, BoxRoomCellsKeepTheMargin) {
  const Map map(test::box_room(4, 3, 2.5));
  const FreeSpace fs(map);  // 0.25 m cells, 0.3 m margin, heights 1.0–1.8.
  // Cell centres at 0.125 + 0.25·k; those farther than 0.3 from every wall: 14 × 10.
  ASSERT_EQ(fs.cells().size(), 140u);
  EXPECT_NEAR(fs.area(), 140 * 0.0625, 1e-12);
  for (const auto& c : fs.cells()) {
    EXPECT_GT(c.x, 0.3);
    EXPECT_LT(c.x, 3.7);
    EXPECT_GT(c.y, 0.3);
    EXPECT_LT(c.y, 2.7);
    EXPECT_NEAR(c.floor_z, 0.0, 1e-5);
  }
  EXPECT_TRUE(fs.contains(2.0, 1.5));
  EXPECT_NEAR(fs.floor_at(2.0, 1.5), 0.0, 1e-5);
  EXPECT_FALSE(fs.contains(0.1, 1.5));   // Within the margin.
  EXPECT_FALSE(fs.contains(-1.0, 1.5));  // Outside the grid.
  EXPECT_FALSE(fs.contains(2.0, 30.0));
  EXPECT_TRUE(std::isnan(fs.floor_at(0.1, 0.1)));
}

TEST(FreeSpace, SampleIsUniformInsideFreeCells) {
  const Map map(test::box_room(4, 3, 2.5));
  const FreeSpace fs(map);
  RandomStream rng(42, 0, 0, StreamPurpose::kTest);
  double sum_x = 0, sum_y = 0;
  constexpr int n = 20000;
  for (int i = 0; i < n; ++i) {
    const FreeCell c = fs.sample(rng);
    ASSERT_TRUE(fs.contains(c.x, c.y)) << c.x << " " << c.y;
    ASSERT_GE(c.x, 0.25);
    ASSERT_LE(c.x, 3.75);
    ASSERT_GE(c.y, 0.25);
    ASSERT_LE(c.y, 2.75);
    ASSERT_EQ(c.floor_z, fs.floor_at(c.x, c.y));
    sum_x += c.x;
    sum_y += c.y;
  }
  // Uniform over [0.25, 3.75]×[0.25, 2.75]: mean (2, 1.5), sd of the mean ≈ 1.0/√n.
  EXPECT_NEAR(sum_x / n, 2.0, 0.03);
  EXPECT_NEAR(sum_y / n, 1.5, 0.03);
}

TEST(FreeSpace, TwoSidedRoomGivesTheSameCells) {
  const Map one(test::box_room(4, 3, 2.5));
  const Map two(two_sided(test::box_room(4, 3, 2.5)));
  EXPECT_EQ(FreeSpace(two).cells().size(), FreeSpace(one).cells().size());
}

TEST(FreeSpace, LowRoomAndNoFloorAreEmpty) {
  // Ceiling below floor + max_height.
  EXPECT_TRUE(FreeSpace(Map(test::box_room(4, 3, 1.5))).empty());
  // Walls and ceiling only: nothing to stand on.
  TriangleMesh no_floor = test::box_room(4, 3, 2.5);
  drop_faces_at_height(no_floor, 0.0f);
  ASSERT_EQ(no_floor.triangles.size(), 10u);
  const FreeSpace fs{Map(std::move(no_floor))};
  EXPECT_TRUE(fs.empty());
  RandomStream rng(1);
  EXPECT_THROW(fs.sample(rng), std::invalid_argument);
}

TEST(FreeSpace, PillarInsideIsNotFree) {
  // A solid pillar 1.2 × 1.2 m up to 2.0 m (below the 2.5 m ceiling) in the middle of the room.
  TriangleMesh mesh = test::box_room(4, 3, 2.5);
  mesh.append(solid_box({1.4f, 0.9f, 0.f}, {2.6f, 2.1f, 2.0f}));
  const FreeSpace fs{Map(std::move(mesh))};
  int far_cells = 0;
  for (const auto& c : fs.cells()) {
    const double d = rect_distance(c.x, c.y, 1.4, 0.9, 2.6, 2.1);
    // Inside the pillar (some centres there are > margin from its sides) must not be free.
    EXPECT_GT(d, 0.25) << c.x << " " << c.y;
  }
  for (double y = 0.375; y < 2.7; y += 0.25)
    for (double x = 0.375; x < 3.7; x += 0.25)
      if (rect_distance(x, y, 1.4, 0.9, 2.6, 2.1) > 0.45) {
        ++far_cells;
        EXPECT_TRUE(fs.contains(x, y)) << x << " " << y;
      }
  EXPECT_GT(far_cells, 40);
}

TEST(FreeSpace, TableIsNeitherFloorNorOverhead) {
  // A 1 m table top 0.72–0.75 m high: cameras on it would hit the ceiling, under it the top.
  TriangleMesh mesh = test::box_room(4, 3, 2.5);
  mesh.append(solid_box({1.5f, 1.0f, 0.72f}, {2.5f, 2.0f, 0.75f}));
  const FreeSpace fs{Map(std::move(mesh))};
  EXPECT_FALSE(fs.empty());
  for (const auto& c : fs.cells()) {
    EXPECT_NEAR(c.floor_z, 0.0, 1e-5);
    // Not over the table, nor where a floor probe (±0.21 m) lands on it.
    EXPECT_GT(rect_distance(c.x, c.y, 1.5, 1.0, 2.5, 2.0), 0.15) << c.x << " " << c.y;
  }
  // Without a ceiling, a 0.4 m table top is too small to stand a camera on (the floor must be
  // flat within ±0.21 m), while the floor around it stays free.
  TriangleMesh open = test::box_room(4, 3, 2.5);
  drop_faces_at_height(open, 2.5f);  // Drop the ceiling.
  open.append(solid_box({1.8f, 1.3f, 0.72f}, {2.2f, 1.7f, 0.75f}));
  const FreeSpace fs_open{Map(std::move(open))};
  EXPECT_FALSE(fs_open.contains(2.0, 1.5));
  EXPECT_TRUE(fs_open.contains(1.0, 1.0));
  for (const auto& c : fs_open.cells()) EXPECT_NEAR(c.floor_z, 0.0, 1e-5);
}

TEST(FreeSpace, ExtrudedOfficeWithThickWallAndDoor) {
  // 6 × 4 m office, 2.6 m ceiling, a 0.2 m thick solid wall at x = 2.9–3.1 from y = 0 to 2.8,
  // leaving a 1.2 m door at y = 2.8–4.0. Built both with and without the ceiling.
  for (const bool ceiling : {true, false}) {
    TriangleMesh mesh = test::box_room(6, 4, 2.6);
    if (!ceiling) drop_faces_at_height(mesh, 2.6f);
    mesh.append(solid_box({2.9f, 0.f, 0.f}, {3.1f, 2.8f, 2.6f}));
    const FreeSpace fs{Map(std::move(mesh))};
    SCOPED_TRACE(ceiling ? "with ceiling" : "open");
    for (const auto& c : fs.cells()) {
      EXPECT_GT(rect_distance(c.x, c.y, 2.9, 0.0, 3.1, 2.8), 0.3 - 1e-6) << c.x << " " << c.y;
      EXPECT_GT(c.x, 0.3);
      EXPECT_LT(c.x, 5.7);
      EXPECT_GT(c.y, 0.3);
      EXPECT_LT(c.y, 3.7);
      EXPECT_NEAR(c.floor_z, 0.0, 1e-5);
    }
    EXPECT_TRUE(fs.contains(1.5, 1.5));   // Left room.
    EXPECT_TRUE(fs.contains(4.5, 1.5));   // Right room.
    EXPECT_TRUE(fs.contains(3.1, 3.4));   // In the door.
    EXPECT_FALSE(fs.contains(3.0, 1.5));  // Inside the wall.
    EXPECT_FALSE(fs.contains(3.0, 2.9));  // Just past the wall's end: within the margin.
    // Two rooms of (2.9 − 0.6) × 3.4 m less the wall's margin, plus the door: ~17 m².
    EXPECT_GT(fs.area(), 14.0);
    EXPECT_LT(fs.area(), 18.0);
  }
}

TEST(FreeSpace, SameCellsForAnyThreadCount) {
  TriangleMesh mesh = test::box_room(12, 9, 2.5);
  mesh.append(solid_box({2.9f, 0.f, 0.f}, {3.1f, 6.f, 2.5f}));
  mesh.append(solid_box({6.f, 4.f, 0.f}, {6.5f, 4.5f, 2.5f}));
  const Map map(std::move(mesh));
  const FreeSpace all(map);
  std::vector<FreeCell> one_thread;
  {
    ThreadLimit limit(1);
    one_thread = FreeSpace(map).cells();
  }
  ASSERT_EQ(all.cells().size(), one_thread.size());
  for (std::size_t i = 0; i < one_thread.size(); ++i) {
    EXPECT_EQ(all.cells()[i].x, one_thread[i].x);
    EXPECT_EQ(all.cells()[i].y, one_thread[i].y);
    EXPECT_EQ(all.cells()[i].floor_z, one_thread[i].floor_z);
  }
}

TEST(FreeSpace, RejectsBadOptions) {
  const Map map(test::box_room(4, 3, 2.5));
  const auto with = [](auto edit) {
    FreeSpaceOptions o;
    edit(o);
    return o;
  };
  EXPECT_THROW(FreeSpace(map, with([](auto& o) { o.cell_size = 0; })), std::invalid_argument);
  EXPECT_THROW(FreeSpace(map, with([](auto& o) { o.min_height = 2.0; })), std::invalid_argument);
  EXPECT_THROW(FreeSpace(map, with([](auto& o) { o.wall_margin = -1; })), std::invalid_argument);
  EXPECT_THROW(FreeSpace(map, with([](auto& o) { o.clearance_rays = 0; })), std::invalid_argument);
  EXPECT_THROW(FreeSpace(map, with([](auto& o) { o.max_floor_drop = 0.5; })),
               std::invalid_argument);
  EXPECT_THROW(FreeSpace(map, with([](auto& o) { o.cell_size = 1e-5; })), std::invalid_argument);
}

TEST(FreeSpace, WillowGarageIsFastAndPlausible) {
  const std::string path = willow_path();
  if (path.empty()) RAYMCL_SKIP_ALLOWED("shared data absent");
  const Map map(load_mesh(path));
  const auto t0 = std::chrono::steady_clock::now();
  const FreeSpace fs(map);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("Willow Garage free space: %zu cells, %.0f m², %.3f s\n", fs.cells().size(),
              fs.area(), seconds);
  EXPECT_LT(seconds, 1.0);
  // The floor plan is ~58 × 48 m with offices, corridors and an outdoor strip outside it.
  EXPECT_GT(fs.area(), 1200.0);
  EXPECT_LT(fs.area(), 2200.0);
  for (const auto& c : fs.cells()) ASSERT_NEAR(c.floor_z, 0.0, 0.05);
  // Every free cell is clear of walls at camera height.
  for (const auto& c : fs.cells()) {
    const Eigen::Vector3f p(static_cast<float>(c.x), static_cast<float>(c.y), 1.4f);
    for (const Eigen::Vector3f& d : {Eigen::Vector3f(1, 0, 0), Eigen::Vector3f(-1, 0, 0),
                                     Eigen::Vector3f(0, 1, 0), Eigen::Vector3f(0, -1, 0)})
      ASSERT_FALSE(map.occluded(p, d, 0.29f)) << c.x << " " << c.y;
  }
}
