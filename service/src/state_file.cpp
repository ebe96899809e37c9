#include "raymcl/service/state_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <Eigen/Eigenvalues>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace raymcl::service {
namespace {

// Bounds a resumed pose must keep: those RAYMCL_INIT accepts (service/src/localizer.cpp), so
// that every particle stays a valid float ray origin for Embree.
constexpr double kMaxCoordinateM = 1e5;
constexpr double kMaxPositionVarianceM2 = 1e6;      // (1000 m)²
constexpr double kMaxRotationVarianceRad2 = 100.0;  // (10 rad)²
// A unit quaternion written with %.17g is exact; a hand-edited one may carry a few digits.
constexpr double kQuaternionNormTolerance = 1e-3;

const char* const kMagic = "raymcl-state";
constexpr std::uintmax_t kMaxStateFileBytes = 64 * 1024;

std::runtime_error error(const std::string& path, const std::string& what) {
  return std::runtime_error(path + ": " + what);
}

std::string system_error(const std::string& what) { return what + ": " + std::strerror(errno); }

/// Writes all of `text` to `fd`, retrying short writes and EINTR.
bool write_all(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

std::string number_text(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

template <class T>
bool parse_whole(const std::string& token, T& value) {
  const char* begin = token.data();
  const char* end = begin + token.size();
  if (begin != end && *begin == '+') ++begin;  // from_chars rejects a leading '+'.
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  return ec == std::errc() && ptr == end && begin != end;
}

}  // namespace

std::string state_file_text(const SavedState& s) {
  std::ostringstream text;
  text << kMagic << ' ' << kStateFileVersion << '\n'
       << "# raymcl-daemon's last TRACKING estimate (docs/lcm_interface.md \"Restarts\")\n"
       << "written_utime " << s.written_utime << '\n'
       << "estimate_utime " << s.estimate_utime << '\n';
  const Eigen::Vector3d p = s.T_map_body.translation();
  const Eigen::Quaterniond q(s.T_map_body.linear());
  text << "T_map_body.position " << number_text(p.x()) << ' ' << number_text(p.y()) << ' '
       << number_text(p.z()) << '\n'
       << "T_map_body.quaternion_wxyz " << number_text(q.w()) << ' ' << number_text(q.x()) << ' '
       << number_text(q.y()) << ' ' << number_text(q.z()) << '\n'
       << "# covariance of T_map_body over (x, y, z, roll, pitch, yaw), map frame, row-major\n"
       << "covariance";
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) text << ' ' << number_text(s.covariance(r, c));
  text << "\nend\n";
  return text.str();
}

void write_state_file(const std::string& path, const SavedState& state) {
  const std::string text = state_file_text(state);
  // Atomic replacement: a reader (or the next start after a crash) sees the old file or the new
  // one. The temporary file has a fixed name, so that a crash leaves at most one behind, which
  // the next write truncates.
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw error(path, system_error("cannot create " + tmp));
  const bool written = write_all(fd, text) && ::fsync(fd) == 0;
  const std::string write_error = written ? "" : system_error("cannot write " + tmp);
  if (::close(fd) != 0 && written) throw error(path, system_error("cannot close " + tmp));
  if (!written) throw error(path, write_error);
  if (::rename(tmp.c_str(), path.c_str()) != 0)
    throw error(path, system_error("cannot rename " + tmp + " over it"));
  // The rename itself is durable once the directory is synced.
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  const std::string dir = parent.empty() ? std::string(".") : parent.string();
  const int dir_fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd < 0) throw error(path, system_error("cannot open directory " + dir));
  const bool synced = ::fsync(dir_fd) == 0;
  const std::string sync_error = synced ? "" : system_error("cannot sync directory " + dir);
  ::close(dir_fd);
  if (!synced) throw error(path, sync_error);
}

SavedState parse_state_text(const std::string& text, const std::string& origin) {
  std::istringstream in(text);
  std::map<std::string, std::vector<std::string>> fields;
  std::string line;
  int line_no = 0;
  bool versioned = false, ended = false;
  while (std::getline(in, line)) {
    ++line_no;
    std::istringstream words(line);
    std::string key;
    if (!(words >> key) || key[0] == '#') continue;
    const std::string where = "line " + std::to_string(line_no) + ": ";
    if (ended) throw error(origin, where + "text after 'end'");
    std::vector<std::string> values;
    for (std::string v; words >> v;) values.push_back(v);
    if (!versioned) {
      int version = 0;
      if (key != kMagic || values.size() != 1 || !parse_whole(values[0], version))
        throw error(origin, where + "not a raymcl state file (expected '" + kMagic + " " +
                                std::to_string(kStateFileVersion) + "')");
      if (version != kStateFileVersion)
        throw error(origin, "version " + values[0] + ", this raymcl reads version " +
                                std::to_string(kStateFileVersion));
      versioned = true;
      continue;
    }
    if (key == "end") {
      if (!values.empty()) throw error(origin, where + "'end' takes no value");
      ended = true;
      continue;
    }
    if (key != "written_utime" && key != "estimate_utime" && key != "T_map_body.position" &&
        key != "T_map_body.quaternion_wxyz" && key != "covariance")
      throw error(origin, where + "unknown key '" + key + "'");
    if (!fields.emplace(key, std::move(values)).second)
      throw error(origin, where + key + ": given twice");
  }
  if (!versioned) throw error(origin, "empty state file");
  if (!ended) throw error(origin, "truncated (no 'end' line)");

  const auto numbers = [&](const std::string& key, std::size_t n) {
    const auto it = fields.find(key);
    if (it == fields.end()) throw error(origin, key + ": missing");
    if (it->second.size() != n)
      throw error(origin, key + ": expected " + std::to_string(n) + " numbers, got " +
                              std::to_string(it->second.size()));
    std::vector<double> v(n);
    for (std::size_t i = 0; i < n; ++i)
      if (!parse_whole(it->second[i], v[i]) || !std::isfinite(v[i]))
        throw error(origin, key + ": '" + it->second[i] + "' is not a finite number");
    return v;
  };
  const auto time = [&](const std::string& key) {
    const auto it = fields.find(key);
    if (it == fields.end()) throw error(origin, key + ": missing");
    std::int64_t t = 0;
    if (it->second.size() != 1 || !parse_whole(it->second[0], t) || t < 0)
      throw error(origin, key + ": expected one non-negative integer (microseconds)");
    return t;
  };

  SavedState s;
  s.written_utime = time("written_utime");
  s.estimate_utime = time("estimate_utime");
  const auto p = numbers("T_map_body.position", 3);
  for (double x : p)
    if (std::abs(x) > kMaxCoordinateM)
      throw error(origin, "T_map_body.position: beyond " + number_text(kMaxCoordinateM) + " m");
  const auto qv = numbers("T_map_body.quaternion_wxyz", 4);
  const Eigen::Quaterniond q(qv[0], qv[1], qv[2], qv[3]);
  if (std::abs(q.norm() - 1.0) > kQuaternionNormTolerance)
    throw error(origin, "T_map_body.quaternion_wxyz: not a unit quaternion (norm " +
                            number_text(q.norm()) + ")");
  s.T_map_body = make_pose({p[0], p[1], p[2]}, q);
  const auto c = numbers("covariance", 36);
  for (int r = 0; r < 6; ++r)
    for (int k = 0; k < 6; ++k) s.covariance(r, k) = c[static_cast<std::size_t>(6 * r + k)];
  const double scale = s.covariance.cwiseAbs().maxCoeff();
  if (!((s.covariance - s.covariance.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * scale))
    throw error(origin, "covariance: not symmetric");
  for (int i = 0; i < 6; ++i) {
    const double cap = i < 3 ? kMaxPositionVarianceM2 : kMaxRotationVarianceRad2;
    if (!(s.covariance(i, i) > 0.0) || s.covariance(i, i) > cap)
      throw error(origin, "covariance: diagonal element " + std::to_string(i) + " is " +
                              number_text(s.covariance(i, i)) + ", need (0, " + number_text(cap) +
                              "]");
  }
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eigen(s.covariance, Eigen::EigenvaluesOnly);
  if (eigen.eigenvalues().minCoeff() < -1e-9 * scale)
    throw error(origin, "covariance: not positive semi-definite");
  return s;
}

SavedState read_state_file(const std::string& path) {
  std::error_code exists_error, type_error, size_error;
  if (!std::filesystem::exists(path, exists_error)) throw error(path, "no such file");
  if (!std::filesystem::is_regular_file(path, type_error)) throw error(path, "not a regular file");
  // A state file is under 2 KB: anything far larger is the wrong file, not read into memory.
  const auto size = std::filesystem::file_size(path, size_error);
  if (!size_error && size > kMaxStateFileBytes)
    throw error(path, "not a raymcl state file (" + std::to_string(size) + " bytes)");
  std::ifstream file(path, std::ios::binary);
  if (!file) throw error(path, system_error("cannot open state file"));
  std::stringstream text;
  text << file.rdbuf();
  return parse_state_text(text.str(), path);
}

std::optional<std::string> state_age_problem(const SavedState& state, std::int64_t now_utime,
                                             double max_age_s) {
  const double age_s = static_cast<double>(now_utime - state.written_utime) * 1e-6;
  if (std::abs(age_s) <= max_age_s) return std::nullopt;
  char text[160];
  if (age_s > 0)
    std::snprintf(text, sizeof text, "stale: written %.1f s ago, more than state.max_age_s %g s",
                  age_s, max_age_s);
  else
    std::snprintf(text, sizeof text,
                  "written %.1f s in the future (the clock went back?), more than "
                  "state.max_age_s %g s",
                  -age_s, max_age_s);
  return text;
}

Vector6d resume_sigma(const Matrix6d& covariance, const Vector6d& floor) {
  Vector6d sigma;
  for (int i = 0; i < 6; ++i)
    sigma[i] = std::max(std::sqrt(std::max(covariance(i, i), 0.0)), floor[i]);
  return sigma;
}

}  // namespace raymcl::service
