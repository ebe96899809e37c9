// The daemon's state file (raymcl/service/state_file.hpp): round trip, every kind of bad file
// refused with a message naming the file and the fault, age, atomic replacement.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "raymcl/service/state_file.hpp"
#include "test_support.hpp"

using namespace raymcl;
using namespace raymcl::service;

namespace {

SavedState sample_state(double x = 3.25) {
  SavedState s;
  s.T_map_body = make_pose_rpy(x, -7.125, 0.1, 0.02, -0.03, 2.5);
  // A covariance with correlations: A·Aᵀ + small diagonal (fixed numbers).
  Matrix6d a;
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) a(r, c) = 0.01 * std::sin(1.0 + r * 6 + c);
  s.covariance = a * a.transpose() + 1e-4 * Matrix6d::Identity();
  s.estimate_utime = 1234567890123;
  s.written_utime = 1765000000000000;
  return s;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void spit(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

/// The message read_state_file throws, or "" when it reads the file.
std::string read_error(const std::string& path) {
  try {
    read_state_file(path);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

/// The file with the line starting with `key` replaced by `line` ("" removes it).
std::string with_line(const std::string& text, const std::string& key, const std::string& line) {
  std::istringstream in(text);
  std::string out, l;
  while (std::getline(in, l)) {
    if (l.rfind(key + " ", 0) == 0 || l == key) {
      if (!line.empty()) out += line + "\n";
    } else {
      out += l + "\n";
    }
  }
  return out;
}

class StateFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::temp_dir(std::string("state_file_") +
                          ::testing::UnitTest::GetInstance()->current_test_info()->name());
    path_ = dir_ + "/raymcl.state";
  }
  std::string dir_, path_;
};

TEST_F(StateFile, RoundTripIsExact) {
  const SavedState s = sample_state();
  write_state_file(path_, s);
  const SavedState r = read_state_file(path_);
  EXPECT_EQ(r.estimate_utime, s.estimate_utime);
  EXPECT_EQ(r.written_utime, s.written_utime);
  EXPECT_LT((r.T_map_body.matrix() - s.T_map_body.matrix()).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_EQ(r.covariance, s.covariance);  // %.17g round-trips every double.
}

TEST_F(StateFile, IsSmallVersionedReadableText) {
  write_state_file(path_, sample_state());
  const std::string text = slurp(path_);
  EXPECT_EQ(text.rfind("raymcl-state 1\n", 0), 0u) << text;
  EXPECT_NE(text.find("\nT_map_body.position 3.25 -7.125 0.10000000000000001\n"), std::string::npos)
      << text;
  EXPECT_NE(text.find("\nestimate_utime 1234567890123\n"), std::string::npos) << text;
  EXPECT_EQ(text.substr(text.size() - 5), "\nend\n");
  EXPECT_LT(text.size(), 2000u);
}

TEST_F(StateFile, MissingFileIsNamed) { EXPECT_EQ(read_error(path_), path_ + ": no such file"); }

TEST_F(StateFile, ADirectoryIsNoStateFile) {
  std::filesystem::create_directories(path_);
  EXPECT_EQ(read_error(path_), path_ + ": not a regular file");
}

TEST_F(StateFile, EveryTruncationIsRefused) {
  write_state_file(path_, sample_state());
  const std::string text = slurp(path_);
  // Every cut short of the final newline (a file cut after "end" is complete) is refused, and the
  // message names the file.
  for (std::size_t n = 0; n + 1 < text.size(); ++n) {
    spit(path_, text.substr(0, n));
    const std::string error = read_error(path_);
    ASSERT_NE(error, "") << "a file cut to " << n << " bytes was read";
    EXPECT_EQ(error.rfind(path_ + ": ", 0), 0u) << error;
  }
  spit(path_, text.substr(0, 40));
  EXPECT_EQ(read_error(path_), path_ + ": truncated (no 'end' line)");
  spit(path_, "");
  EXPECT_EQ(read_error(path_), path_ + ": empty state file");
}

TEST_F(StateFile, GarbageIsRefused) {
  spit(path_, "hello world\n");
  EXPECT_EQ(read_error(path_),
            path_ + ": line 1: not a raymcl state file (expected 'raymcl-state 1')");
  std::string bytes;
  for (int i = 0; i < 512; ++i) bytes += static_cast<char>((i * 37 + 11) % 256);
  spit(path_, bytes);
  EXPECT_EQ(read_error(path_).rfind(path_ + ": ", 0), 0u);
  spit(path_, std::string(100000, 'x'));
  EXPECT_EQ(read_error(path_), path_ + ": not a raymcl state file (100000 bytes)");
  const std::string text = (write_state_file(path_, sample_state()), slurp(path_));
  spit(path_, with_line(text, "end", "bogus 1 2\nend"));
  EXPECT_NE(read_error(path_).find("unknown key 'bogus'"), std::string::npos);
  spit(path_, text + "end\n");
  EXPECT_NE(read_error(path_).find("text after 'end'"), std::string::npos);
}

TEST_F(StateFile, NonFiniteNumbersAreRefused) {
  write_state_file(path_, sample_state());
  const std::string text = slurp(path_);
  for (const std::string bad : {"nan", "inf", "-inf", "1e400", "0x1p3", "1.5m"}) {
    spit(path_, with_line(text, "T_map_body.position", "T_map_body.position 1 " + bad + " 0"));
    EXPECT_EQ(read_error(path_),
              path_ + ": T_map_body.position: '" + bad + "' is not a finite number");
  }
  std::string covariance = "covariance nan";
  for (int i = 1; i < 36; ++i) covariance += " 0";
  spit(path_, with_line(text, "covariance", covariance));
  EXPECT_EQ(read_error(path_), path_ + ": covariance: 'nan' is not a finite number");
}

TEST_F(StateFile, MissingOrMalformedFieldsAreNamed) {
  write_state_file(path_, sample_state());
  const std::string text = slurp(path_);
  for (const std::string key : {"written_utime", "estimate_utime", "T_map_body.position",
                                "T_map_body.quaternion_wxyz", "covariance"}) {
    spit(path_, with_line(text, key, ""));
    EXPECT_EQ(read_error(path_), path_ + ": " + key + ": missing");
  }
  spit(path_, with_line(text, "T_map_body.position", "T_map_body.position 1 2"));
  EXPECT_EQ(read_error(path_), path_ + ": T_map_body.position: expected 3 numbers, got 2");
  spit(path_, with_line(text, "written_utime", "written_utime 12.5"));
  EXPECT_EQ(read_error(path_),
            path_ + ": written_utime: expected one non-negative integer (microseconds)");
  spit(path_, with_line(text, "estimate_utime", "estimate_utime 1\nestimate_utime 2"));
  EXPECT_NE(read_error(path_).find("estimate_utime: given twice"), std::string::npos);
  spit(path_, with_line(text, "T_map_body.position", "T_map_body.position 1e6 0 0"));
  EXPECT_NE(read_error(path_).find("T_map_body.position: beyond"), std::string::npos);
  spit(path_, with_line(text, "T_map_body.quaternion_wxyz", "T_map_body.quaternion_wxyz 0 0 0 0"));
  EXPECT_NE(read_error(path_).find("not a unit quaternion"), std::string::npos);
}

TEST_F(StateFile, InvalidCovariancesAreRefused) {
  const auto refused = [&](const Matrix6d& covariance) {
    SavedState s = sample_state();
    s.covariance = covariance;
    write_state_file(path_, s);
    return read_error(path_);
  };
  const Matrix6d good = sample_state().covariance;
  Matrix6d asymmetric = good;
  asymmetric(0, 1) += 1e-3;
  EXPECT_EQ(refused(asymmetric), path_ + ": covariance: not symmetric");
  Matrix6d negative = good;
  negative(2, 2) = -0.01;
  EXPECT_NE(refused(negative).find("covariance: diagonal element 2 is -0.01"), std::string::npos);
  EXPECT_NE(refused(Matrix6d::Zero()).find("covariance: diagonal element 0 is 0"),
            std::string::npos);
  Matrix6d indefinite = Matrix6d::Identity();
  indefinite(0, 1) = indefinite(1, 0) = 2.0;  // Eigenvalues 3 and -1.
  EXPECT_EQ(refused(indefinite), path_ + ": covariance: not positive semi-definite");
  EXPECT_EQ(refused(good), "");
}

TEST_F(StateFile, AnotherVersionIsRefused) {
  write_state_file(path_, sample_state());
  const std::string text = slurp(path_);
  spit(path_, "raymcl-state 2" + text.substr(text.find('\n')));
  EXPECT_EQ(read_error(path_), path_ + ": version 2, this raymcl reads version 1");
}

TEST_F(StateFile, AgeIsJudgedByTheWallClockWritten) {
  SavedState s = sample_state();
  const std::int64_t written = s.written_utime;
  EXPECT_FALSE(state_age_problem(s, written + 29'000'000, 30.0));
  EXPECT_FALSE(state_age_problem(s, written, 30.0));
  const auto stale = state_age_problem(s, written + 31'000'000, 30.0);
  ASSERT_TRUE(stale);
  EXPECT_EQ(*stale, "stale: written 31.0 s ago, more than state.max_age_s 30 s");
  // A file from the future (a clock that went back) is no more trustworthy than an old one.
  const auto future = state_age_problem(s, written - 40'000'000, 30.0);
  ASSERT_TRUE(future);
  EXPECT_NE(future->find("in the future"), std::string::npos);
}

TEST_F(StateFile, ResumeSigmaIsTheCovarianceAtLeastTheFloor) {
  const Vector6d floor = (Vector6d() << 0.3, 0.3, 0.05, 0.035, 0.035, 0.087).finished();
  Matrix6d covariance = Matrix6d::Zero();
  covariance.diagonal() << 0.01 * 0.01, 1.0, 0.0, 0.2 * 0.2, 1e-8, 0.5 * 0.5;
  const Vector6d sigma = resume_sigma(covariance, floor);
  EXPECT_DOUBLE_EQ(sigma[0], 0.3);  // 1 cm converged: the floor.
  EXPECT_DOUBLE_EQ(sigma[1], 1.0);  // Wider than the floor: kept.
  EXPECT_DOUBLE_EQ(sigma[2], 0.05);
  EXPECT_DOUBLE_EQ(sigma[3], 0.2);
  EXPECT_DOUBLE_EQ(sigma[4], 0.035);
  EXPECT_DOUBLE_EQ(sigma[5], 0.5);
}

TEST_F(StateFile, ALeftoverTemporaryFileIsNeverRead) {
  // A writer killed mid-write leaves <file>.tmp: the state file is the previous one.
  const std::string tmp = path_ + ".tmp";
  spit(tmp, "raymcl-state 1\nwritten_utime 5\nestimate_utime 3\nT_map_body.position 1 2");
  EXPECT_EQ(read_error(path_), path_ + ": no such file");
  write_state_file(path_, sample_state(1.0));
  EXPECT_FALSE(std::filesystem::exists(tmp));  // The next write truncated and renamed it.
  spit(tmp, "raymcl-state 1\nwritten_utime 5\n");
  EXPECT_EQ(read_state_file(path_).T_map_body.translation().x(), 1.0);
  write_state_file(path_, sample_state(2.0));
  EXPECT_EQ(read_state_file(path_).T_map_body.translation().x(), 2.0);
}

TEST_F(StateFile, AWriterKilledAtAnyMomentLeavesAWholeFile) {
  write_state_file(path_, sample_state(0.0));
  for (int round = 0; round < 12; ++round) {
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      // Writes as fast as it can until killed.
      for (int i = 1;; ++i) write_state_file(path_, sample_state(static_cast<double>(i)));
    }
    // Killed after a different delay each round, so that the kill lands at different points of
    // a write; whatever the point, the file reads.
    std::this_thread::sleep_for(std::chrono::microseconds(1500 + 1700 * round));
    ::kill(child, SIGKILL);
    int status = 0;
    ::waitpid(child, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status));
    EXPECT_EQ(read_error(path_), "") << "round " << round;
  }
}

TEST_F(StateFile, WriteFailureNamesTheFile) {
  const std::string path = dir_ + "/no/such/dir/raymcl.state";
  try {
    write_state_file(path, sample_state());
    FAIL() << "wrote into a missing directory";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ": cannot create " + path + ".tmp: ", 0), 0u)
        << e.what();
  }
}

}  // namespace
