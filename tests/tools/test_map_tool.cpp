// Runs the built raymcl-map: regenerates the bundled maps byte for byte, extrudes a real SLAM
// map, and checks info/convert output, exit codes and one-line errors.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "program_runner.hpp"
#include "raymcl/mesh_io.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;

const std::string kSource = RAYMCL_SOURCE_DIR;
using raymcl::test::ProgramResult;
using raymcl::test::read_file;

void write(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

class MapTool : public raymcl::test::ProgramTest {
 protected:
  MapTool() : ProgramTest("raymcl-map") {}
};

// The bundled maps, made exactly as maps/README.md says.
struct BundledMap {
  const char* name;
  const char* args;  // after "extrude", with the output path appended
};
const BundledMap kMaps[] = {
    {"office/office.ply", "maps/office/office.yaml --boxes maps/office/office_boxes.yaml"},
    {"room/room.ply", "maps/room/room.yaml --boxes maps/room/room_boxes.yaml"},
};

TEST_F(MapTool, RegeneratesBundledMapsByteForByte) {
  for (const auto& m : kMaps) {
    std::string args = m.args;
    args = std::regex_replace(args, std::regex("maps/"), kSource + "/maps/");
    const std::string out = path(fs::path(m.name).filename().string());
    const ProgramResult r = run("extrude " + args + " " + out);
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string committed = read_file(kSource + "/maps/" + m.name);
    ASSERT_FALSE(committed.empty()) << m.name;
    EXPECT_TRUE(read_file(out) == committed)
        << "maps/" << m.name << " is stale: regenerate it with the command in maps/README.md";
  }
}

TEST_F(MapTool, InfoPrintsTriangleCountAndFreeSpace) {
  const std::string office = kSource + "/maps/office/office.ply";
  const auto mesh = raymcl::load_mesh(office);
  ProgramResult r = run("info " + office);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("triangles:  " + std::to_string(mesh.triangles.size()) + "\n"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("size:       40.00 x 30.00 x 2.50 m"), std::string::npos) << r.out;

  r = run("info " + office + " --json --height 1.2");
  ASSERT_EQ(r.code, 0) << r.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.out, m, std::regex("\"triangles\": ([0-9]+)"))) << r.out;
  EXPECT_EQ(std::stoul(m[1]), mesh.triangles.size());
  ASSERT_TRUE(std::regex_search(r.out, m, std::regex("\"area\": ([0-9.]+)"))) << r.out;
  // Inside the walls 39.4 × 29.4 m; rooms, wall margins and furniture take their share.
  EXPECT_GT(std::stod(m[1]), 600.0);
  EXPECT_LT(std::stod(m[1]), 1000.0);
  EXPECT_NE(r.out.find("\"height\": 1.2"), std::string::npos) << r.out;
}

TEST_F(MapTool, ConvertRewritesAsBinaryPly) {
  const std::string room = kSource + "/maps/room/room.ply";
  const ProgramResult r = run("convert " + room + " " + path("room.ply") + " --scale 2");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto a = raymcl::load_mesh(room), b = raymcl::load_mesh(path("room.ply"));
  EXPECT_EQ(a.triangles.size(), b.triangles.size());
  EXPECT_TRUE(b.bounds().max().isApprox(2.0f * a.bounds().max()));
  EXPECT_EQ(read_file(path("room.ply")).rfind("ply\nformat binary_little_endian 1.0\n", 0), 0u);
}

TEST_F(MapTool, ExtrudesAsciiPgmWithRowOrderAndNegate) {
  // 4 × 3 pixels, P2 with comments. Top image row black = occupied = the largest map y.
  write(path("top.pgm"),
        "P2\n# a comment\n4 3\n# another\n255\n0 0 0 0\n254 254 254 254\n254 254 254 254\n");
  write(path("top.yaml"), "image: top.pgm\nresolution: 1.0\norigin: [10.0, 20.0, 0.0]\n");
  ProgramResult r =
      run("extrude " + path("top.yaml") + " " + path("top.ply") + " --no-floor --no-ceiling");
  ASSERT_EQ(r.code, 0) << r.err;
  auto mesh = raymcl::load_mesh(path("top.ply"));
  // One 4 × 1 wall block: 4 sides + top.
  EXPECT_EQ(mesh.triangles.size(), 10u);
  EXPECT_TRUE(mesh.bounds().min().isApprox(Eigen::Vector3f(10, 22, 0)));
  EXPECT_TRUE(mesh.bounds().max().isApprox(Eigen::Vector3f(14, 23, 2.5f)));

  // negate: white is occupied, so the two bottom rows become the wall block.
  write(path("neg.yaml"), "image: top.pgm\nresolution: 0.5\norigin: [0, 0, 0]\nnegate: 1\n");
  r = run("extrude " + path("neg.yaml") + " " + path("neg.ply") +
          " --height 3 --no-floor --no-ceiling");
  ASSERT_EQ(r.code, 0) << r.err;
  mesh = raymcl::load_mesh(path("neg.ply"));
  EXPECT_EQ(mesh.triangles.size(), 10u);
  EXPECT_TRUE(mesh.bounds().max().isApprox(Eigen::Vector3f(2, 1, 3)));

  // A box list in both forms.
  write(path("boxes.yaml"),
        "boxes:\n  - {min: [0, 0, 0], max: [1, 1, 1]}\n  - {name: b, center: [3, 3, 1], size: [1, "
        "2, 2]}\n");
  r = run("extrude " + path("top.yaml") + " " + path("boxes.ply") + " --boxes " +
          path("boxes.yaml"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("2 boxes"), std::string::npos) << r.out;
  mesh = raymcl::load_mesh(path("boxes.ply"));
  EXPECT_NEAR(mesh.bounds().min().x(), 0.0f, 1e-6);
  EXPECT_NEAR(mesh.bounds().min().y(), 0.0f, 1e-6);
}

TEST_F(MapTool, ExtrudesWillowGarageSlamMap) {
  // The definition directly: raymcl::test::shared_data_dir() lives in a library compiled
  // without it.
  const std::string pgm = RAYMCL_SHARED_DATA_DIR "/willow-full.pgm";
  if (!fs::exists(pgm)) RAYMCL_SKIP_ALLOWED("no " << pgm);
  write(path("willow.yaml"), "image: " + pgm +
                                 "\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\n"
                                 "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const ProgramResult r = run("extrude " + path("willow.yaml") + " " + path("willow.ply"));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto mesh = raymcl::load_mesh(path("willow.ply"));
  // Count cells as map_server classifies them, to compare with unmerged geometry.
  const std::string image = read_file(pgm);
  const std::string pixels = image.substr(image.size() - 540 * 587);
  std::size_t occupied = 0, free_cells = 0;
  for (const unsigned char v : pixels) {
    const double p = (255.0 - v) / 255.0;
    occupied += p > 0.65;
    free_cells += p < 0.196;
  }
  EXPECT_EQ(occupied, 8419u);
  // Unmerged: a floor and a ceiling quad per free cell, a box per occupied cell — 1.3M
  // triangles. Merged rectangles and wall runs: about 54k.
  const std::size_t unmerged = 4 * free_cells + 12 * occupied;
  EXPECT_LT(mesh.triangles.size(), unmerged / 20);
  EXPECT_LT(mesh.triangles.size(), 60000u);
  EXPECT_GT(mesh.triangles.size(), 20000u);
  const Eigen::Vector3f size = mesh.bounds().sizes();
  EXPECT_NEAR(size.x(), 54.0f, 0.01f);
  EXPECT_NEAR(size.y(), 58.7f, 0.01f);
  EXPECT_NEAR(size.z(), 2.5f, 1e-4f);
}

TEST_F(MapTool, HelpForEachCommand) {
  for (const char* command : {"--help", "info --help", "convert --help", "extrude --help"}) {
    const ProgramResult r = run(command);
    EXPECT_EQ(r.code, 0) << command;
    EXPECT_NE(r.out.find("usage: raymcl-map"), std::string::npos) << command << "\n" << r.out;
  }
}

TEST_F(MapTool, BadArgumentsExitTwo) {
  const std::string office = kSource + "/maps/office/office.ply";
  expect_error("", 2, "missing command");
  expect_error("frobnicate", 2, "unknown command 'frobnicate'");
  expect_error("info", 2, "missing argument MAP");
  expect_error("info " + office + " --bogus", 2, "--bogus");
  expect_error("info " + office + " --scale abc", 2, "--scale");
  expect_error("info " + office + " --scale -1", 2, "--scale");
  expect_error("info " + office + " --up-axis w", 2, "--up-axis");
  expect_error("convert " + office, 2, "missing argument OUT");
  expect_error("extrude a.yaml b.ply --height -1", 2, "--height");
  expect_error("extrude a.yaml b.ply c.ply", 2, "extrude");
}

TEST_F(MapTool, BadFilesExitOneNamingTheFile) {
  expect_error("info " + path("nope.ply"), 1, path("nope.ply") + ": no such file");
  expect_error("extrude " + path("nope.yaml") + " " + path("o.ply"), 1, path("nope.yaml"));

  write(path("nores.yaml"), "image: x.pgm\norigin: [0, 0, 0]\n");
  expect_error("extrude " + path("nores.yaml") + " " + path("o.ply"), 1,
               path("nores.yaml") + ": missing key 'resolution'");
  write(path("badres.yaml"), "image: x.pgm\nresolution: fine\norigin: [0, 0, 0]\n");
  expect_error("extrude " + path("badres.yaml") + " " + path("o.ply"), 1, "key 'resolution'");
  write(path("badorigin.yaml"), "image: x.pgm\nresolution: 0.1\norigin: [0, 0]\n");
  expect_error("extrude " + path("badorigin.yaml") + " " + path("o.ply"), 1, "key 'origin'");
  write(path("syntax.yaml"), "image: [x.pgm\n");
  expect_error("extrude " + path("syntax.yaml") + " " + path("o.ply"), 1,
               path("syntax.yaml") + ": line");

  // The image is resolved next to the YAML.
  write(path("noimage.yaml"), "image: absent.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n");
  expect_error("extrude " + path("noimage.yaml") + " " + path("o.ply"), 1,
               path("absent.pgm") + ": no such file");
  write(path("short.pgm"), std::string("P5\n4 4\n255\n") + std::string(5, '\0'));
  write(path("short.yaml"), "image: short.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n");
  expect_error("extrude " + path("short.yaml") + " " + path("o.ply"), 1,
               path("short.pgm") + ": truncated");
  write(path("notpgm.pgm"), "P6\n1 1\n255\nabc");
  write(path("notpgm.yaml"), "image: notpgm.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n");
  expect_error("extrude " + path("notpgm.yaml") + " " + path("o.ply"), 1, "not a PGM");

  write(path("ok.pgm"), "P2 2 1 255 0 254\n");
  write(path("ok.yaml"), "image: ok.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n");
  write(path("boxes.yaml"),
        "boxes:\n  - {min: [0, 0, 0], max: [1, 1, 1]}\n  - {min: [0, 0, 0], max: [1, 1]}\n");
  expect_error(
      "extrude " + path("ok.yaml") + " " + path("o.ply") + " --boxes " + path("boxes.yaml"), 1,
      path("boxes.yaml") + ": key 'boxes[1].max'");
  expect_error("extrude " + path("ok.yaml") + " " + path("nodir/o.ply"), 1, path("nodir/o.ply"));
  EXPECT_EQ(run("extrude " + path("ok.yaml") + " " + path("o.ply")).code, 0);
}

}  // namespace
