// Runs the built raymcl-scenarios on the bundled room: the recordings are made, replayed and
// summed up in a table and JSON; a second run reuses them; bad arguments give one line and 2.
#include <gtest/gtest.h>

#include <regex>
#include <string>

#include "program_runner.hpp"

using namespace raymcl;

namespace {

class Scenarios : public test::ProgramTest {
 protected:
  Scenarios() : ProgramTest("raymcl-scenarios") {}
  std::string suite(const std::string& extra) const {
    return "--map " RAYMCL_SOURCE_DIR
           "/maps/room/room.ply --quick --intrinsics 80,60,65.625,65.625,39.5,29.5 "
           "--cache " +
           path("cache") + " --out " + path("runs") + " --json " + path("results.json") + " " +
           extra;
  }
};

/// The table row of a scenario, split at '|'.
std::vector<std::string> row(const std::string& table, const std::string& name) {
  std::vector<std::string> cells;
  const auto at = table.find("| " + name + " |");
  if (at == std::string::npos) return cells;
  const std::string line = table.substr(at, table.find('\n', at) - at);
  std::size_t start = 1;
  for (std::size_t bar = line.find('|', start); bar != std::string::npos;
       start = bar + 1, bar = line.find('|', start)) {
    std::string cell = line.substr(start, bar - start);
    cell.erase(0, cell.find_first_not_of(' '));
    cell.erase(cell.find_last_not_of(' ') + 1);
    cells.push_back(cell);
  }
  return cells;
}

}  // namespace

TEST_F(Scenarios, RecordsReplaysAndReportsThenReusesTheRecordings) {
  // Tracking with VO bursts, and the robot on its tilted mount (its config gets the mount).
  const test::ProgramResult first = run(suite("--only vo-bursts,robot-tilted --quiet"));
  ASSERT_EQ(first.code, 0) << first.out << first.err;
  for (const std::string name : {"vo-bursts", "robot-tilted"}) {
    const auto cells = row(first.out, name);
    ASSERT_EQ(cells.size(), 13u) << name << "\n" << first.out;
    EXPECT_GT(std::stoi(cells[1]), 50) << name;    // frames
    EXPECT_LT(std::stod(cells[2]), 0.3) << name;   // median error of a tracked camera
    EXPECT_GT(std::stod(cells[5]), 50.0) << name;  // % TRACKING
    // Searches "N (M)": M of them while tracked, never more than N; no switch on a tracked run.
    std::smatch searches;
    ASSERT_TRUE(std::regex_match(cells[7], searches, std::regex("([0-9]+) \\(([0-9]+)\\)")))
        << name << ": " << cells[7];
    EXPECT_LE(std::stoi(searches[2]), std::stoi(searches[1])) << name;
    EXPECT_EQ(cells[8], "0") << name;  // switches
    EXPECT_EQ(cells[12].find("(cached)"), std::string::npos) << name;
  }
  const std::string config = test::read_file(path("runs") + "/robot-tilted/config.yaml");
  EXPECT_NE(config.find("rpy_deg: [-110, 5, -90]"), std::string::npos) << config;
  const std::string json = test::read_file(path("results.json"));
  EXPECT_NE(json.find("\"scenario\": \"robot-tilted\""), std::string::npos);
  EXPECT_NE(json.find("\"searches_while_tracked\": "), std::string::npos);
  // Both runs start from their pose and are never kidnapped: the false-alarm line sums them.
  EXPECT_NE(first.out.find("false alarms: "), std::string::npos) << first.out;
  EXPECT_NE(first.out.find(" searches in 2 runs started from their pose"), std::string::npos)
      << first.out;
  EXPECT_NE(json.find("\"cached\": false"), std::string::npos);

  const test::ProgramResult second = run(suite("--only vo-bursts --quiet"));
  ASSERT_EQ(second.code, 0) << second.err;
  EXPECT_NE(row(second.out, "vo-bursts").back().find("(cached)"), std::string::npos) << second.out;
  EXPECT_EQ(row(second.out, "robot-tilted").size(), 0u);
}

TEST_F(Scenarios, ListsAndRejectsBadArguments) {
  const test::ProgramResult list = run(suite("--list"));
  ASSERT_EQ(list.code, 0) << list.err;
  for (const std::string name :
       {"handheld30-world", "robot-tilted", "kidnap-s1", "no-vo", "vo-bursts", "global-s1"})
    EXPECT_NE(list.out.find(name), std::string::npos) << name;
  // The room's furniture list is found beside it and used to move furniture.
  EXPECT_NE(list.out.find("--move-furniture " RAYMCL_SOURCE_DIR "/maps/room/room_boxes.yaml"),
            std::string::npos);
  expect_error(suite("--only nonsense"), 2, "nonsense");
  expect_error("--only a", 2, "--map");
  expect_error("--map " + path("nope.ply"), 1, "nope.ply");
  expect_error(suite("--jobs 0"), 2, "--jobs");
}
