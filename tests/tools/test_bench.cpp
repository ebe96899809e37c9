// Runs the built raymcl-bench on the small bundled room: JSON lines with every key and
// self-consistent numbers, one line per configuration, the PNG chart, the table, and the exit
// codes and one-line errors for bad flags and missing maps.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "program_runner.hpp"
#include "raymcl/mesh_io.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;

const std::string kRoom = RAYMCL_SOURCE_DIR "/maps/room/room.ply";

// ---- A minimal JSON reader: objects, strings, numbers, true/false/null (no arrays needed). ----
struct Json {
  enum class Type { kNull, kBool, kNumber, kString, kObject } type = Type::kNull;
  double number = 0.0;
  std::string string;
  std::map<std::string, std::shared_ptr<Json>> object;

  bool has(const std::string& key) const { return object.count(key) > 0; }
  const Json& at(const std::string& key) const {
    const auto it = object.find(key);
    if (it == object.end()) throw std::runtime_error("missing key " + key);
    return *it->second;
  }
  double num(const std::string& key) const {
    const Json& j = at(key);
    if (j.type != Type::kNumber) throw std::runtime_error(key + " is not a number");
    return j.number;
  }
};

class JsonParser {
 public:
  explicit JsonParser(const std::string& text) : s_(text) {}
  Json parse_document() {
    Json j = value();
    skip();
    if (i_ != s_.size()) fail("trailing characters");
    return j;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("JSON: " + what + " at offset " + std::to_string(i_));
  }
  void skip() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  bool eat(char c) {
    skip();
    if (i_ < s_.size() && s_[i_] == c) return ++i_, true;
    return false;
  }
  void expect(char c) {
    if (!eat(c)) fail(std::string("expected '") + c + "'");
  }
  std::string str() {
    expect('"');
    std::string out;
    while (i_ < s_.size() && s_[i_] != '"') {
      char c = s_[i_++];
      if (c == '\\') {
        if (i_ >= s_.size()) fail("bad escape");
        c = s_[i_++];
        if (c == 'u') {
          if (i_ + 4 > s_.size()) fail("bad \\u");
          out += static_cast<char>(std::stoi(s_.substr(i_, 4), nullptr, 16));
          i_ += 4;
          continue;
        }
        c = c == 'n' ? '\n' : c == 't' ? '\t' : c;
      }
      out += c;
    }
    expect('"');
    return out;
  }
  Json value() {
    skip();
    Json j;
    if (i_ >= s_.size()) fail("unexpected end");
    const char c = s_[i_];
    if (c == '{') {
      ++i_;
      j.type = Json::Type::kObject;
      if (eat('}')) return j;
      do {
        skip();
        const std::string key = str();
        expect(':');
        if (j.object.count(key)) fail("duplicate key " + key);
        j.object[key] = std::make_shared<Json>(value());
      } while (eat(','));
      expect('}');
    } else if (c == '"') {
      j.type = Json::Type::kString;
      j.string = str();
    } else if (s_.compare(i_, 4, "true") == 0 || s_.compare(i_, 5, "false") == 0) {
      j.type = Json::Type::kBool;
      j.number = s_[i_] == 't';
      i_ += s_[i_] == 't' ? 4 : 5;
    } else if (s_.compare(i_, 4, "null") == 0) {
      i_ += 4;
    } else {
      std::size_t used = 0;
      try {
        j.number = std::stod(s_.substr(i_), &used);
      } catch (const std::exception&) {
        fail("bad value");
      }
      if (!std::isfinite(j.number)) fail("non-finite number");
      j.type = Json::Type::kNumber;
      i_ += used;
    }
    return j;
  }

  const std::string& s_;
  std::size_t i_ = 0;
};

// ---- Running the tool. ----
using raymcl::test::ProgramResult;
using raymcl::test::read_file;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(line);
  return lines;
}

// Width and height from a PNG's IHDR chunk (big-endian at bytes 16..23), or {-1, -1}.
std::pair<int, int> png_size(const std::string& bytes) {
  static const std::string kSignature = "\x89PNG\r\n\x1a\n";
  if (bytes.size() < 24 || bytes.compare(0, 8, kSignature) != 0 ||
      bytes.compare(12, 4, "IHDR") != 0)
    return {-1, -1};
  const auto be32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (std::size_t k = 0; k < 4; ++k) v = (v << 8) | static_cast<unsigned char>(bytes[at + k]);
    return static_cast<int>(v);
  };
  return {be32(16), be32(20)};
}

class BenchTool : public raymcl::test::ProgramTest {
 protected:
  BenchTool() : ProgramTest("raymcl-bench") {}

  // A failing run: also nothing on stdout (no half-written JSON).
  void expect_error(const std::string& args, int code, const std::string& needle) const {
    ProgramTest::expect_error(args, code, needle);
    EXPECT_TRUE(run(args).out.empty()) << args;
  }
};

const char* const kStages[] = {"predict", "raycast", "score", "resample", "estimate", "total"};

TEST_F(BenchTool, JsonLinesAreCompleteAndConsistent) {
  const std::string png = path("chart.png");
  // 2 maps × 2 particle counts × 2 sizes × 1 thread count × 2 spreads = 16 configurations.
  const ProgramResult r = run("--map " + kRoom + " --map " + kRoom +
                              " --particles 100,200 --size 20x15,8x6"
                              " --threads 1 --repeat 2 --json --png " +
                              png + " --png-size 800x500");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto lines = lines_of(r.out);
  ASSERT_EQ(lines.size(), 16u) << r.out;

  const std::size_t room_triangles = raymcl::load_mesh(kRoom).triangles.size();
  std::multiset<std::string> configs;
  for (const std::string& line : lines) {
    SCOPED_TRACE(line);
    Json j;
    ASSERT_NO_THROW(j = JsonParser(line).parse_document());
    ASSERT_EQ(j.type, Json::Type::kObject);
    for (const char* key : {"map",
                            "triangles",
                            "particles",
                            "width",
                            "height",
                            "threads",
                            "spread",
                            "repeats",
                            "ms",
                            "ms_min",
                            "ms_max",
                            "mrays_per_s",
                            "particles_at_10hz",
                            "max_rss_mb",
                            "wall_ms",
                            "cores_used",
                            "cpu_ms",
                            "load1",
                            "update_cpu_ms",
                            "particles_at_10hz_cpu",
                            "hit_fraction",
                            "prototype"})
      ASSERT_TRUE(j.has(key)) << key;
    EXPECT_GT(j.num("cpu_ms"), 0.0);
    EXPECT_GT(j.num("update_cpu_ms"), 0.0);
    EXPECT_LE(j.num("update_cpu_ms"), j.num("cpu_ms") + 1e-6);
    EXPECT_NEAR(j.num("particles_at_10hz_cpu"),
                std::floor(100.0 * j.num("threads") / (j.num("cpu_ms") / j.num("particles"))), 1.0);
    // The closed room: (almost) every ray of a particle inside it hits a wall within 8 m.
    EXPECT_GT(j.num("hit_fraction"), 0.9);
    EXPECT_LE(j.num("hit_fraction"), 1.0);
    const Json& proto = j.at("prototype");
    for (const char* key :
         {"packets_ms", "single_ms", "packets_cpu_ms", "single_cpu_ms", "packets_mrays_per_s",
          "single_mrays_per_s", "best_mrays_per_s", "speedup", "speedup_cpu"})
      ASSERT_TRUE(proto.has(key)) << key;
    const double rays = j.num("particles") * j.num("width") * j.num("height");
    EXPECT_NEAR(proto.num("packets_mrays_per_s"), rays / (proto.num("packets_ms") * 1e3),
                1e-6 * proto.num("packets_mrays_per_s"));
    EXPECT_NEAR(proto.num("single_mrays_per_s"), rays / (proto.num("single_ms") * 1e3),
                1e-6 * proto.num("single_mrays_per_s"));
    EXPECT_EQ(proto.num("best_mrays_per_s"),
              std::max(proto.num("packets_mrays_per_s"), proto.num("single_mrays_per_s")));
    EXPECT_NEAR(proto.num("speedup"), j.num("mrays_per_s") / proto.num("best_mrays_per_s"),
                1e-6 * proto.num("speedup"));
    EXPECT_NEAR(
        proto.num("speedup_cpu"),
        std::min(proto.num("packets_cpu_ms"), proto.num("single_cpu_ms")) / j.num("update_cpu_ms"),
        1e-6 * proto.num("speedup_cpu"));
    for (const char* object : {"ms", "ms_min", "ms_max"}) {
      ASSERT_EQ(j.at(object).type, Json::Type::kObject);
      for (const char* stage : kStages)
        ASSERT_TRUE(j.at(object).has(stage)) << object << "." << stage;
    }
    EXPECT_EQ(j.at("map").string, kRoom);
    EXPECT_EQ(j.num("triangles"), static_cast<double>(room_triangles));
    EXPECT_EQ(j.num("threads"), 1.0);
    EXPECT_EQ(j.num("repeats"), 2.0);
    EXPECT_EQ(j.num("resampled"), 2.0) << "resampling must run in every timed step";
    const std::string spread = j.at("spread").string;
    EXPECT_TRUE(spread == "tracking" || spread == "global") << spread;
    const double n = j.num("particles"), w = j.num("width"), h = j.num("height");
    configs.insert(std::to_string(int(n)) + " " + std::to_string(int(w)) + "x" +
                   std::to_string(int(h)) + " " + spread);

    const Json &med = j.at("ms"), &lo = j.at("ms_min"), &hi = j.at("ms_max");
    double stage_max_median = 0.0, sum_min = 0.0, sum_max = 0.0;
    for (const char* stage : kStages) {
      EXPECT_GE(med.num(stage), 0.0) << stage;
      EXPECT_LE(lo.num(stage), med.num(stage)) << stage;
      EXPECT_LE(med.num(stage), hi.num(stage)) << stage;
      if (std::string(stage) == "total") continue;
      stage_max_median = std::max(stage_max_median, med.num(stage));
      sum_min += lo.num(stage);
      sum_max += hi.num(stage);
    }
    // total = median over repeats of the per-repeat stage sums (README): at least every stage's
    // median, and between the sums of the stage minima and maxima.
    const double total = med.num("total"), eps = 1e-6;
    EXPECT_GT(total, 0.0);
    EXPECT_GE(total + eps, stage_max_median);
    EXPECT_GE(total + eps, sum_min);
    EXPECT_LE(total, sum_max + eps);
    // The step timer sees (almost) everything the outside clock sees.
    EXPECT_LE(total, j.num("wall_ms") + eps);

    const double raycast = med.num("raycast");
    ASSERT_GT(raycast, 0.0);
    EXPECT_NEAR(j.num("mrays_per_s"), n * w * h / (raycast * 1e3), 1e-6 * j.num("mrays_per_s"));
    EXPECT_NEAR(j.num("particles_at_10hz"), std::floor(100.0 / (total / n)), 1.0);
    EXPECT_GT(j.num("max_rss_mb"), 1.0);
  }
  // Each configuration twice (the room is given twice), none missing.
  for (const char* n : {"100", "200"})
    for (const char* size : {"20x15", "8x6"})
      for (const char* spread : {"tracking", "global"})
        EXPECT_EQ(configs.count(std::string(n) + " " + size + " " + spread), 2u)
            << n << size << spread;

  const std::string bytes = read_file(png);
  ASSERT_FALSE(bytes.empty()) << png;
  EXPECT_EQ(png_size(bytes), std::make_pair(800, 500));
}

TEST_F(BenchTool, TableHasOneRowPerConfiguration) {
  const ProgramResult r = run("--map " + kRoom +
                              " --particles 50 --size 20x15 --threads 1,2 --spread tracking"
                              " --repeat 1 --png " +
                              path("default.png"));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto lines = lines_of(r.out);
  // Comment line, column header, rule, then one row per configuration.
  ASSERT_EQ(lines.size(), 5u) << r.out;
  EXPECT_EQ(lines[0].rfind("# raymcl-bench:", 0), 0u) << lines[0];
  EXPECT_NE(lines[1].find("raycast"), std::string::npos);
  EXPECT_NE(lines[1].find("rss MB"), std::string::npos);
  EXPECT_EQ(lines[3].rfind("room", 0), 0u) << lines[3];
  EXPECT_EQ(png_size(read_file(path("default.png"))), std::make_pair(1000, 600));

  const ProgramResult md = run("--map " + kRoom +
                               " --particles 50 --size 20x15 --threads 1 --spread global"
                               " --repeat 1 --markdown");
  ASSERT_EQ(md.code, 0) << md.err;
  const auto md_lines = lines_of(md.out);
  ASSERT_EQ(md_lines.size(), 4u) << md.out;
  EXPECT_EQ(md_lines[0].rfind("raymcl-bench:", 0), 0u) << md_lines[0];
  EXPECT_EQ(md_lines[1].rfind("| map |", 0), 0u) << md_lines[1];
  EXPECT_EQ(md_lines[3].rfind("| room | ", 0), 0u) << md_lines[3];
}

// A trajectory through the room (camera optical frame: z forward, here along map +x or +y).
std::string write_room_trajectory(const std::string& path) {
  std::ofstream out(path);
  out << "# t tx ty tz qx qy qz qw\n";
  // Optical frame looking along map +x: R = [[0,0,1],[-1,0,0],[0,-1,0]] as a quaternion.
  out << "0.0 1.5 2.5 1.4 -0.5 0.5 -0.5 0.5\n";
  out << "0.1 2.5 2.5 1.4 -0.5 0.5 -0.5 0.5\n";
  out << "0.2 3.5 2.0 1.3 -0.5 0.5 -0.5 0.5\n";
  return path;
}

TEST_F(BenchTool, PosesFromATrajectory) {
  const std::string tum = write_room_trajectory(path("room.tum"));
  const ProgramResult r = run("--map " + kRoom + " --poses " + tum +
                              " --spread tracking,trajectory --sigma 0.1,0.1,0.02,0,0,3"
                              " --particles 64 --size 16x12 --threads 1 --repeat 3 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto lines = lines_of(r.out);
  ASSERT_EQ(lines.size(), 2u) << r.out;
  std::set<std::string> spreads;
  for (const std::string& line : lines) {
    SCOPED_TRACE(line);
    const Json j = JsonParser(line).parse_document();
    spreads.insert(j.at("spread").string);
    EXPECT_EQ(j.num("repeats"), 3.0);
    // Particles within decimetres of poses 1 m from the walls of a closed room: every ray hits.
    EXPECT_GT(j.num("hit_fraction"), 0.99);
    EXPECT_GT(j.num("valid_pixels"), 16.0 * 12.0 * 0.9);
  }
  EXPECT_EQ(spreads, (std::set<std::string>{"tracking", "trajectory"}));
  // Without the prototype there is no prototype object and no hit fraction.
  const ProgramResult plain = run("--map " + kRoom + " --poses " + tum +
                                  " --spread tracking --particles 16 --size 8x6 --threads 1"
                                  " --repeat 1 --no-prototype --json");
  ASSERT_EQ(plain.code, 0) << plain.err;
  const Json j = JsonParser(lines_of(plain.out).at(0)).parse_document();
  EXPECT_FALSE(j.has("prototype"));
  EXPECT_FALSE(j.has("hit_fraction"));
}

TEST_F(BenchTool, BadArgumentsExitTwoWithOneLine) {
  expect_error("--spread trajectory", 2, "--poses");
  expect_error("--sigma 1,2,3", 2, "--sigma");
  expect_error("--sigma 0.5,0.5,0.05,0,0,-10", 2, "--sigma");
  expect_error("--bogus", 2, "bogus");
  expect_error("--size 20by15", 2, "--size");
  expect_error("--size 0x15", 2, "--size");
  expect_error("--particles 0", 2, "--particles");
  expect_error("--particles 10,,20", 2, "--particles");
  expect_error("--threads two", 2, "--threads");
  expect_error("--spread sideways", 2, "sideways");
  expect_error("--repeat 0", 2, "--repeat");
  expect_error("--json --markdown", 2, "--markdown");
  expect_error("--particle-packets sometimes", 2, "--particle-packets");
}

TEST_F(BenchTool, ParticlePacketsAreSweptInnermost) {
  const ProgramResult r = run("--map " + kRoom +
                              " --particles 40,64 --size 16x12 --threads 1 --spread tracking"
                              " --sigma 0.05,0.05,0.02,0,0,1 --particle-packets off,on,auto"
                              " --repeat 1 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto lines = lines_of(r.out);
  ASSERT_EQ(lines.size(), 6u) << r.out;
  const char* expected[] = {"off", "on", "auto"};
  for (std::size_t i = 0; i < lines.size(); ++i) {
    SCOPED_TRACE(lines[i]);
    const Json j = JsonParser(lines[i]).parse_document();
    EXPECT_EQ(j.num("particles"), i < 3 ? 40.0 : 64.0);
    const std::string mode = j.at("particle_packets").string;
    EXPECT_EQ(mode, expected[i % 3]);
    ASSERT_EQ(j.at("particle_packets_used").type, Json::Type::kBool);
    EXPECT_EQ(j.at("particle_packets_used").number == 1.0, mode != "off");
    // Only auto measures the spread: a cloud of σ 5 cm and 1° is tighter than a ray group.
    if (mode == "auto")
      EXPECT_LT(j.num("spread_ratio"), 1.0);
    else
      EXPECT_EQ(j.at("spread_ratio").type, Json::Type::kNull);
  }
}

TEST_F(BenchTool, MissingMapExitsOneNamingIt) {
  const std::string missing = path("no_such_map.ply");
  expect_error("--map " + kRoom + "," + missing + " --particles 10 --size 4x3 --json", 1, missing);
  expect_error("--map " + kRoom + " --png " + path("no/such/dir/chart.png"), 1,
               "no/such/dir/chart.png");
  expect_error("--map " + kRoom + " --poses " + path("no_such.tum"), 1, "no_such.tum");
  std::ofstream(path("bad.tum")) << "0.0 1 2 3 0 0 0\n";  // Seven numbers.
  expect_error("--map " + kRoom + " --poses " + path("bad.tum") + " --particles 8 --size 4x3", 1,
               "bad.tum");
}

}  // namespace
