#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "raymcl/mesh_io.hpp"
#include "test_support.hpp"

using namespace raymcl;

namespace {

std::string willow_path() { return test::shared_data_file("willow_garage.ply"); }

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

/// Total area and area-weighted CCW normal: invariant under vertex reordering.
struct AreaNormal {
  double area = 0.0;
  Eigen::Vector3d normal_sum = Eigen::Vector3d::Zero();  // Σ area · unit normal.
};
AreaNormal area_normal(const TriangleMesh& mesh) {
  AreaNormal r;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>();
    const Eigen::Vector3d c =
        (mesh.vertices[t[1]].cast<double>() - a).cross(mesh.vertices[t[2]].cast<double>() - a);
    r.area += 0.5 * c.norm();
    r.normal_sum += 0.5 * c;
  }
  return r;
}

Eigen::Vector3d tri_normal(const TriangleMesh& mesh, std::size_t i) {
  const auto& t = mesh.triangles[i];
  const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>();
  return (mesh.vertices[t[1]].cast<double>() - a)
      .cross(mesh.vertices[t[2]].cast<double>() - a)
      .normalized();
}

std::string base64(const std::string& bytes) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += {k[v >> 18], k[(v >> 12) & 63], k[(v >> 6) & 63], k[v & 63]};
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    out += {k[v >> 18], k[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == bytes.size()) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (static_cast<unsigned char>(bytes[i + 1]) << 8);
    out += {k[v >> 18], k[(v >> 12) & 63], k[(v >> 6) & 63], '='};
  }
  return out;
}

template <typename T>
void append_raw(std::string& s, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  s.append(b, sizeof(T));
}

}  // namespace

TEST(Mesh, ParseUpAxis) {
  EXPECT_EQ(parse_up_axis("x"), UpAxis::kX);
  EXPECT_EQ(parse_up_axis("Y"), UpAxis::kY);
  EXPECT_EQ(parse_up_axis("z"), UpAxis::kZ);
  EXPECT_THROW(parse_up_axis("up"), std::invalid_argument);
  EXPECT_THROW(parse_up_axis(""), std::invalid_argument);
}

TEST(Mesh, BoundsOfEmptyAndBox) {
  const TriangleMesh empty;
  EXPECT_TRUE(empty.bounds().min().isZero());
  EXPECT_TRUE(empty.bounds().max().isZero());
  const auto box = test::box_room(4, 3, 2.5).bounds();
  EXPECT_NEAR((box.min() - Eigen::Vector3f(0, 0, 0)).norm(), 0.f, 1e-6f);
  EXPECT_NEAR((box.max() - Eigen::Vector3f(4, 3, 2.5)).norm(), 0.f, 1e-6f);
}

TEST(Mesh, AppendShiftsIndicesAndKeepsColoursOnlyWhenBothHaveThem) {
  TriangleMesh a = test::box_room(1, 1, 1);
  TriangleMesh b = test::box_room(2, 2, 2);
  a.colors.assign(a.vertices.size(), {255, 0, 0});
  b.colors.assign(b.vertices.size(), {0, 255, 0});
  TriangleMesh ab = a;
  ab.append(b);
  ASSERT_EQ(ab.vertices.size(), 16u);
  ASSERT_EQ(ab.triangles.size(), 24u);
  EXPECT_EQ(ab.triangles[12], (b.triangles[0].array() + 8).matrix());
  ASSERT_EQ(ab.colors.size(), 16u);
  EXPECT_EQ(ab.colors[8][1], 255);

  TriangleMesh no_color = test::box_room(1, 1, 1);
  no_color.append(b);
  EXPECT_TRUE(no_color.colors.empty());
  a.append(test::box_room(1, 1, 1));
  EXPECT_TRUE(a.colors.empty());

  TriangleMesh empty;  // Appending to an empty mesh keeps the other's colours.
  empty.append(b);
  EXPECT_EQ(empty.colors.size(), 8u);
}

TEST(Mesh, DropDegenerate) {
  TriangleMesh m = test::box_room(1, 1, 1);
  m.vertices.push_back({0.5f, 0.f, 0.f});  // Collinear with vertices 0 and 1.
  m.triangles.push_back({0, 1, 8});        // Zero area.
  m.triangles.push_back({0, 0, 1});        // Repeated index.
  m.triangles.push_back({0, 1, 42});       // Out of range.
  m.triangles.push_back({-1, 1, 2});       // Negative.
  EXPECT_EQ(m.drop_degenerate(), 4u);
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_EQ(m.degenerate_dropped, 4u);
  EXPECT_EQ(m.drop_degenerate(), 0u);
}

TEST(Mesh, LoadsAsciiPlyWithColoursAndDropsDegenerate) {
  const std::string dir = test::temp_dir("mesh_ascii_ply");
  const std::string path = dir + "/quad.ply";
  write_text(path,
             "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float "
             "y\nproperty float z\n"
             "property uchar red\nproperty uchar green\nproperty uchar blue\n"
             "element face 3\nproperty list uchar int vertex_indices\nend_header\n"
             "0 0 0 255 0 0\n2 0 0 0 255 0\n2 1 0 0 0 255\n0 1 0 10 20 30\n1 0 0 0 0 0\n"
             "3 0 1 2\n3 0 2 3\n3 0 4 1\n");
  const TriangleMesh m = load_mesh(path);
  EXPECT_EQ(m.triangles.size(), 2u);
  EXPECT_EQ(m.degenerate_dropped, 1u);
  ASSERT_EQ(m.colors.size(), m.vertices.size());
  EXPECT_NEAR(area_normal(m).area, 2.0, 1e-6);
  EXPECT_NEAR(area_normal(m).normal_sum.z(), 2.0, 1e-6);  // CCW from above: +Z.
  // The vertex at (0, 1, 0) kept its colour.
  bool found = false;
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    if ((m.vertices[i] - Eigen::Vector3f(0, 1, 0)).norm() < 1e-6f) {
      found = true;
      EXPECT_EQ(m.colors[i][0], 10);
      EXPECT_EQ(m.colors[i][1], 20);
      EXPECT_EQ(m.colors[i][2], 30);
    }
  }
  EXPECT_TRUE(found);
}

TEST(Mesh, WritePlyRoundTripsBinary) {
  const std::string dir = test::temp_dir("mesh_binary_ply");
  TriangleMesh box = test::box_room(4, 3, 2.5);
  box.colors.resize(box.vertices.size());
  for (std::size_t i = 0; i < box.vertices.size(); ++i)
    box.colors[i] = {static_cast<std::uint8_t>(10 * i), 7, static_cast<std::uint8_t>(200 - i)};
  const std::string path = dir + "/box.ply";
  write_ply(box, path);
  {
    std::ifstream in(path, std::ios::binary);
    std::string header(64, '\0');
    in.read(header.data(), 64);
    EXPECT_NE(header.find("format binary_little_endian 1.0"), std::string::npos);
  }
  const TriangleMesh m = load_mesh(path);
  ASSERT_EQ(m.triangles.size(), 12u);
  ASSERT_EQ(m.vertices.size(), 8u);
  ASSERT_EQ(m.colors.size(), 8u);
  const AreaNormal want = area_normal(box), got = area_normal(m);
  EXPECT_NEAR(got.area, want.area, 1e-5);
  EXPECT_NEAR((got.normal_sum - want.normal_sum).norm(), 0.0, 1e-5);
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    for (std::size_t j = 0; j < box.vertices.size(); ++j) {
      if ((m.vertices[i] - box.vertices[j]).norm() < 1e-6f) {
        EXPECT_EQ(m.colors[i], box.colors[j]);
      }
    }
  }
  // Without colours, and a write failure names the path.
  TriangleMesh plain = test::box_room(1, 1, 1);
  write_ply(plain, dir + "/plain.ply");
  EXPECT_TRUE(load_mesh(dir + "/plain.ply").colors.empty());
  try {
    write_ply(plain, dir + "/no/such/dir/x.ply");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(dir + "/no/such/dir/x.ply"), std::string::npos);
  }
}

TEST(Mesh, LoadsObjWithScaleAndQuads) {
  const std::string dir = test::temp_dir("mesh_obj");
  const std::string path = dir + "/two.obj";
  // Two objects, one a quad (triangulated on load), in inches.
  write_text(path,
             "o floor\nv 0 0 0\nv 100 0 0\nv 100 50 0\nv 0 50 0\nf 1 2 3 4\n"
             "o wall\nv 0 0 0\nv 0 0 80\nv 0 50 0\nf 5 7 6\n");
  const TriangleMesh m = load_mesh(path, {0.0254, UpAxis::kZ});
  EXPECT_EQ(m.triangles.size(), 3u);
  const auto b = m.bounds();
  EXPECT_NEAR(b.max().x(), 2.54f, 1e-5f);
  EXPECT_NEAR(b.max().y(), 1.27f, 1e-5f);
  EXPECT_NEAR(b.max().z(), 2.032f, 1e-5f);
  EXPECT_NEAR(area_normal(m).area, 0.0254 * 0.0254 * (100 * 50 + 0.5 * 50 * 80), 1e-6);
}

TEST(Mesh, YUpBecomesZUpByProperRotation) {
  const std::string dir = test::temp_dir("mesh_yup");
  const std::string path = dir + "/yup.obj";
  // A floor in the file's XZ plane (Y up), CCW seen from +Y, plus a point 2 up at x = 1, z = -3.
  write_text(path,
             "v 0 0 0\nv 0 0 -1\nv 1 0 0\nv 1 2 -3\nv 1 2.5 -3\nv 1.5 2 -3\nf 1 3 2\nf 4 5 6\n");
  const TriangleMesh m = load_mesh(path, {1.0, UpAxis::kY});
  ASSERT_EQ(m.triangles.size(), 2u);
  // Floor normal: file +Y → map +Z (a proper rotation keeps CCW winding meaningful).
  int floor_index = std::abs(tri_normal(m, 0).z()) > 0.5 ? 0 : 1;
  EXPECT_NEAR((tri_normal(m, floor_index) - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-6);
  // File point (1, 2, -3) → map (1, 3, 2): x kept, file −Z (forward) → map +Y, file +Y → map +Z.
  bool found = false;
  for (const auto& v : m.vertices) found |= (v - Eigen::Vector3f(1, 3, 2)).norm() < 1e-5f;
  EXPECT_TRUE(found);
  const auto b = m.bounds();
  EXPECT_NEAR(b.min().z(), 0.f, 1e-6f);
  EXPECT_NEAR(b.max().z(), 2.5f, 1e-6f);

  // X-up: file +X → map +Z, also proper.
  const TriangleMesh mx = load_mesh(path, {1.0, UpAxis::kX});
  EXPECT_NEAR(mx.bounds().max().z(), 1.5f, 1e-6f);
  EXPECT_NEAR((area_normal(mx).area - area_normal(m).area), 0.0, 1e-6);
}

TEST(Mesh, LoadsAsciiAndBinaryStl) {
  const std::string dir = test::temp_dir("mesh_stl");
  write_text(dir + "/a.stl",
             "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 1 "
             "0\nendloop\nendfacet\n"
             "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 1 0\nvertex 0 1 "
             "0\nendloop\nendfacet\n"
             "endsolid t\n");
  const TriangleMesh a = load_mesh(dir + "/a.stl");
  EXPECT_EQ(a.triangles.size(), 2u);
  EXPECT_EQ(a.vertices.size(), 4u);  // Shared corners welded.
  EXPECT_NEAR(area_normal(a).normal_sum.z(), 1.0, 1e-6);

  std::string bin(80, ' ');
  append_raw<std::uint32_t>(bin, 2);
  const float tris[2][12] = {{0, 0, 1, 0, 0, 0, 2, 0, 0, 2, 2, 0},
                             {0, 0, 1, 0, 0, 0, 2, 2, 0, 0, 2, 0}};
  for (const auto& t : tris) {
    for (float f : t) append_raw(bin, f);
    append_raw<std::uint16_t>(bin, 0);
  }
  write_text(dir + "/b.stl", bin);
  const TriangleMesh b = load_mesh(dir + "/b.stl", {0.5, UpAxis::kZ});
  EXPECT_EQ(b.triangles.size(), 2u);
  EXPECT_NEAR(area_normal(b).area, 1.0, 1e-6);  // 2×2 quad scaled by 0.5.
}

TEST(Mesh, MergesGltfNodesWithTheirTransforms) {
  const std::string dir = test::temp_dir("mesh_gltf");
  // One triangle mesh instanced by two nodes: translated along file X and along file Y (up).
  std::string buffer;
  for (float f : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 0.f, -1.f}) append_raw(buffer, f);
  for (std::uint16_t i : {0, 1, 2}) append_raw(buffer, i);
  append_raw<std::uint16_t>(buffer, 0);  // Pad to 4 bytes.
  const std::string gltf = R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0,1]}],
 "nodes":[{"mesh":0,"translation":[5,0,0]},{"mesh":0,"translation":[0,2,0]}],
 "meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],
 "buffers":[{"byteLength":44,"uri":"data:application/octet-stream;base64,)" +
                           base64(buffer) + R"("}],
 "bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":6}],
 "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,-1],"max":[1,0,0]},
              {"bufferView":1,"componentType":5123,"count":3,"type":"SCALAR"}]})";
  write_text(dir + "/two.gltf", gltf);
  const TriangleMesh m = load_mesh(dir + "/two.gltf", {1.0, UpAxis::kY});
  ASSERT_EQ(m.triangles.size(), 2u);
  const auto b = m.bounds();
  // File x ∈ [0, 6], file −z ∈ [0, 1] → map y, file y ∈ [0, 2] → map z.
  EXPECT_NEAR(b.min().x(), 0.f, 1e-6f);
  EXPECT_NEAR(b.max().x(), 6.f, 1e-6f);
  EXPECT_NEAR(b.min().y(), 0.f, 1e-6f);
  EXPECT_NEAR(b.max().y(), 1.f, 1e-6f);
  EXPECT_NEAR(b.min().z(), 0.f, 1e-6f);
  EXPECT_NEAR(b.max().z(), 2.f, 1e-6f);
  for (std::size_t i = 0; i < 2; ++i)
    EXPECT_NEAR(tri_normal(m, i).z(), 1.0, 1e-6);  // Facing file +Y = up.
}

TEST(Mesh, ErrorsNameThePath) {
  const std::string dir = test::temp_dir("mesh_errors");
  const auto expect_error = [](const std::string& path, const std::string& reason) {
    try {
      load_mesh(path);
      FAIL() << "expected an error for " << path;
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(path + ": ", 0), 0u) << what;
      EXPECT_NE(what.find(reason), std::string::npos) << what;
    }
  };
  expect_error(dir + "/missing.ply", "no such file");
  write_text(dir + "/empty.obj", "");
  expect_error(dir + "/empty.obj", "empty");
  write_text(dir + "/garbage.ply", "this is not a mesh\n\x01\x02\x03");
  expect_error(dir + "/garbage.ply", "");
  // Headers on which assimp 5.2's PLY reader loops forever (tests/fuzz/regression/mesh/): an
  // error, not a hang.
  write_text(dir + "/no_end.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n");
  expect_error(dir + "/no_end.ply", "no end_header line");
  write_text(dir + "/property_first.ply", "ply\nformat ascii 1.0\nproperty float x\nend_header");
  expect_error(dir + "/property_first.ply", "line 3: property before any element");
  write_text(dir + "/header_only.ply",
             "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nend_header");
  expect_error(dir + "/header_only.ply", "ends the file");
  // ... and one on which it overflows the heap (valgrind): a second "element vertex".
  write_text(dir + "/twice.ply",
             "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nelement vertex 2\n"
             "property float x\nend_header\n0\n1\n2\n");
  expect_error(dir + "/twice.ply", "line 5: element 'vertex' declared twice");
  write_text(dir + "/capitals.ply", "Ply\nformat ascii 1.0\nelement vertex 3\n");
  expect_error(dir + "/capitals.ply", "line 1: a PLY file starts with a line 'ply'");
  write_text(dir + "/points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  expect_error(dir + "/points.obj", "");
  write_text(dir + "/flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
  expect_error(dir + "/flat.obj", "");
  EXPECT_THROW(load_mesh(dir + "/flat.obj", {-1.0, UpAxis::kZ}), std::invalid_argument);
}

TEST(Mesh, LoadsWillowGarage) {
  const std::string path = willow_path();
  if (path.empty()) RAYMCL_SKIP_ALLOWED("shared data absent");
  const TriangleMesh m = load_mesh(path);
  // The file holds 13,839 faces, 248 of them exactly zero-area (collinear corners).
  EXPECT_EQ(m.triangles.size() + m.degenerate_dropped, 13839u);
  EXPECT_EQ(m.degenerate_dropped, 248u);
  EXPECT_EQ(m.vertices.size(), 3522u);
  const auto b = m.bounds();
  EXPECT_NEAR(b.min().x(), 0.0, 0.05);
  EXPECT_NEAR(b.max().x(), 58.64, 0.05);
  EXPECT_NEAR(b.min().y(), -3.79, 0.05);
  EXPECT_NEAR(b.max().y(), 44.83, 0.05);
  EXPECT_NEAR(b.min().z(), 0.0, 0.01);
  EXPECT_NEAR(b.max().z(), 2.84, 0.01);
}

TEST(Mesh, ColoursSurviveAtSharedPositions) {
  // Two surfaces meeting at an edge, each with its own colour (as the extruded maps are): the
  // loader must not merge their vertices and lose one colour.
  TriangleMesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 0}, {1, 0, 0}, {0, 0, 1}};
  mesh.triangles = {{0, 1, 2}, {3, 5, 4}};
  mesh.colors = {{255, 0, 0}, {255, 0, 0}, {255, 0, 0}, {0, 0, 255}, {0, 0, 255}, {0, 0, 255}};
  const std::string path = raymcl::test::temp_dir("mesh_colours") + "/two.ply";
  write_ply(mesh, path);
  const TriangleMesh loaded = load_mesh(path);
  ASSERT_EQ(loaded.colors.size(), loaded.vertices.size());
  ASSERT_EQ(loaded.triangles.size(), 2u);
  for (const auto& tri : loaded.triangles) {
    const auto& c0 = loaded.colors[tri[0]];
    for (int k = 1; k < 3; ++k) EXPECT_EQ(loaded.colors[tri[k]], c0) << "a triangle mixes colours";
  }
  EXPECT_NE(loaded.colors[loaded.triangles[0][0]], loaded.colors[loaded.triangles[1][0]]);
}

namespace {

/// A tetrahedron as PLY: `vertex_props` / `face_props` are extra header lines of those elements,
/// `vertices` / `faces` the ascii data lines.
const char* const kPlyHead =
    "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float "
    "z\n";
const char* const kTetraVertices = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n";
const char* const kFaceHead =
    "element face 4\nproperty list uchar int vertex_indices\nend_header\n";
const char* const kTetraFaces = "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";

std::string load_error(const std::string& path, const std::string& text) {
  write_text(path, text);
  try {
    load_mesh(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Mesh, PlyCheckRefusesWhatAssimpWouldTrust) {
  // Each file is refused before assimp reads it, with a line naming the file and the place.
  const std::string dir = test::temp_dir("mesh_ply_check");
  const std::string path = dir + "/bad.ply";
  const std::string head = kPlyHead, verts = kTetraVertices, faces = kTetraFaces;
  const auto expect_error = [&](const std::string& text, const std::string& reason) {
    const std::string what = load_error(path, text);
    EXPECT_EQ(what.rfind(path + ": ", 0), 0u) << what;
    EXPECT_NE(what.find(reason), std::string::npos) << "want '" << reason << "', got: " << what;
  };
  // A vertex index far beyond the vertices: assimp allocated by it (24 GB for 600 bytes; found
  // by tests/fuzz/fuzz_mesh, tests/fuzz/regression/mesh/ply_huge_vertex_index_out_of_memory).
  expect_error(
      head + kFaceHead + verts + "3 0 2 3333333333\n" + faces.substr(8),
      "element 'face' 0: 'vertex_indices' item 2: 3333333333 is out of range for its type");
  expect_error(head + kFaceHead + verts + "3 0 2 1\n3 0 1 4\n" + faces.substr(16),
               "element 'face' 1: vertex index 4 is outside the 4 vertices");
  expect_error(head + kFaceHead + verts + "3 0 -1 1\n" + faces.substr(8),
               "vertex index -1 is outside");
  expect_error(head + kFaceHead + verts + "3 0 1\n" + faces.substr(8),
               "element 'face' 0: 'vertex_indices' item 2: missing (the line ends)");
  expect_error(head + "element face 1\nproperty list char int vertex_indices\nend_header\n" +
                   verts + "-3 0 1 2\n",
               "element 'face' 0: list 'vertex_indices' has a negative count");
  expect_error(head + kFaceHead + verts + "0\n" + faces.substr(8),
               "element 'face' 0: 'vertex_indices' is empty");
  // Counts the data does not hold.
  expect_error(
      "ply\nformat ascii 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\n"
      "property float z\n" +
          std::string(kFaceHead) + verts + faces,
      "element 'vertex' claims 4000000000 instances but only 56 bytes follow");
  expect_error("ply\nformat ascii 1.0\nelement vertex 99999999999\n",
               "line 3: expected 'element <name> <count>'");
  expect_error(head + kFaceHead + verts + faces.substr(0, 16),
               "element 'face' 2: missing (file truncated)");
  expect_error(head + kFaceHead + verts + faces + "3 0 1 2\n",
               "data continues after the last element");
  // Values that are not of their type.
  expect_error(head + kFaceHead + "0 0 0\n1 zero 0\n" + verts.substr(12) + faces,
               "element 'vertex' 1: property 'y': 'zero' is not a number");
  expect_error(head + kFaceHead + "0 0 0 7\n" + verts.substr(6) + faces,
               "element 'vertex' 0: more values");
  expect_error(
      head + kFaceHead + verts + "300 0 1 2\n" + faces.substr(8),
      "element 'face' 0: count of list 'vertex_indices': 300 is out of range for its type");
  expect_error(head + kFaceHead + verts + "3 0 1.5 2\n" + faces.substr(8),
               "'vertex_indices' item 1: '1.5' is not an integer");
  // Header grammar.
  expect_error("ply\nformat ascii 2.0\n", "line 2: expected 'format");
  expect_error("ply\nformat xml 1.0\n", "line 2: unknown format 'xml'");
  expect_error("ply\nelement vertex 4\nproperty float x\nend_header\n0\n",
               "line 4: end_header before a format line");
  expect_error(head + "property float x\n" + kFaceHead + verts + faces,
               "line 7: property 'x' declared twice");
  expect_error(head + "property half w\n" + kFaceHead, "line 7: unknown property type 'half'");
  expect_error(head + "property list float int w\n" + kFaceHead,
               "line 7: expected 'property list <integer type>");
  expect_error(head + "element face 4\nproperty list uchar float vertex_indices\nend_header\n",
               "line 8: 'vertex_indices' must be a list of integers");
  expect_error(head + "\n" + kFaceHead, "line 7: blank line");
  expect_error(head + "texture foo.png\n" + kFaceHead, "line 7: unknown keyword 'texture'");
  expect_error(head + "element empty 3\n" + kFaceHead + verts + faces,
               "line 7: element 'empty' has instances but no properties");
  // Not a mesh.
  expect_error(
      "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int "
      "vertex_indices\nend_header\n3 0 1 2\n",
      "no 'element vertex'");
  expect_error(
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n0 "
      "0\n",
      "line 3: element 'vertex' has no scalar property 'z'");
  expect_error(head + "end_header\n" + verts, "no faces");
  expect_error(
      "ply\nformat ascii 1.0\nelement face 4\nproperty list uchar int vertex_indices\nelement "
      "vertex 4\n"
      "property float x\nproperty float y\nproperty float z\nend_header\n" +
          faces + verts,
      "line 3: element 'face' comes before element 'vertex'");
  // Binary: too few bytes for the claimed vertices.
  std::string binary =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\n" +
      std::string(kFaceHead);
  for (int i = 0; i < 11; ++i) append_raw(binary, 0.f);
  expect_error(binary, "element 'vertex' 3: property 'z': missing (the file ends)");
}

TEST(Mesh, PlyCheckAcceptsTheFormatsVariety) {
  // What real writers produce passes the check and loads through assimp: comments, obj_info,
  // CRLF line ends, extra properties and elements, double coordinates, uint and short indices,
  // quads, big-endian binary.
  const std::string dir = test::temp_dir("mesh_ply_variety");
  const auto load_text = [&](const std::string& name, const std::string& text) {
    write_text(dir + "/" + name, text);
    return load_mesh(dir + "/" + name);
  };
  const std::string faces = kTetraFaces;
  TriangleMesh m =
      load_text("ascii.ply", std::string(kPlyHead) + kFaceHead + kTetraVertices + faces);
  EXPECT_EQ(m.triangles.size(), 4u);
  EXPECT_NEAR(area_normal(m).normal_sum.norm(), 0.0, 1e-6);  // Closed and consistently wound.

  m = load_text(
      "crlf.ply",
      "ply\r\nformat ascii 1.0\r\ncomment made by hand\r\nobj_info test\r\nelement vertex 4\r\n"
      "property double x\r\nproperty double y\r\nproperty double z\r\nproperty float nx\r\n"
      "element face 4\r\nproperty list uchar uint vertex_index\r\nproperty uchar flags\r\n"
      "element edge 1\r\nproperty int vertex1\r\nproperty int vertex2\r\nend_header\r\n"
      "0 0 0 1\r\n1 0 0 1\r\n0 1 0 1\r\n0 0 1.5e0 1\r\n"
      "3 0 2 1 0\r\n3 0 1 3 0\r\n3 0 3 2 0\r\n3 1 2 3 0\r\n0 1\r\n");
  EXPECT_EQ(m.triangles.size(), 4u);
  EXPECT_NEAR(m.bounds().max().z(), 1.5f, 1e-6f);

  m = load_text("quad.ply",
                std::string(kPlyHead) +
                    "element face 1\nproperty list uchar short vertex_indices\nend_header\n" +
                    "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n");
  EXPECT_EQ(m.triangles.size(), 2u);
  EXPECT_NEAR(area_normal(m).area, 1.0, 1e-6);

  std::string big =
      "ply\nformat binary_big_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n";
  const auto put_be = [&](auto value) {
    char b[sizeof(value)];
    std::memcpy(b, &value, sizeof(value));
    std::reverse(b, b + sizeof(value));
    big.append(b, sizeof(value));
  };
  const float xyz[4][3] = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0, 0, 2}};
  for (const auto& v : xyz)
    for (int k = 0; k < 3; ++k) put_be(v[k]);
  const int tetra[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  for (const auto& f : tetra) {
    big += '\3';
    for (int k = 0; k < 3; ++k) put_be(static_cast<std::int32_t>(f[k]));
  }
  write_text(dir + "/big.ply", big);
  m = load_mesh(dir + "/big.ply");
  EXPECT_EQ(m.triangles.size(), 4u);
  EXPECT_NEAR(m.bounds().max().x(), 2.f, 1e-6f);
  EXPECT_NEAR(area_normal(m).normal_sum.norm(), 0.0, 1e-6);
}

TEST(Mesh, PlyOnlyThroughTheCheck) {
  // A file assimp would guess is PLY from "ply" in its first bytes never reaches assimp's PLY
  // reader unchecked: by its magic or its extension it is checked, otherwise PLY is not guessed.
  const std::string dir = test::temp_dir("mesh_ply_route");
  const std::string bad_index = std::string(kPlyHead) + kFaceHead + kTetraVertices +
                                "3 0 2 3333333333\n" + std::string(kTetraFaces).substr(8);
  for (const std::string name : {"a.dat", "b.PLY", "c"}) {
    const std::string what = load_error(dir + "/" + name, bad_index);
    EXPECT_NE(what.find("element 'face' 0: 'vertex_indices' item 2: 3333333333 is out of range"),
              std::string::npos)
        << name << ": " << what;
  }
  // "ply" not at the start: not a PLY file, and assimp does not take it for one.
  const std::string what = load_error(dir + "/d.dat", "# a ply\n" + bad_index);
  EXPECT_EQ(what.rfind(dir + "/d.dat: ", 0), 0u) << what;
  EXPECT_EQ(what.find("PLY"), std::string::npos) << what;
}
