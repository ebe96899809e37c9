#include "rigid_transform_file.hpp"

#include <Eigen/SVD>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace raymcl::recording {

Pose3d read_rigid_transform(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::vector<double> values;
  std::string line;
  while (std::getline(in, line)) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream fields(line);
    std::string token;
    while (fields >> token) {
      // strtod, not operator>>: it reads "inf" and "nan" (7-Scenes marks lost frames so), which
      // are then refused below with a clear message rather than as "not a number".
      char* end = nullptr;
      const double v = std::strtod(token.c_str(), &end);
      if (end == token.c_str() || *end != '\0')
        throw std::runtime_error(path + ": '" + token + "' is not a number");
      values.push_back(v);
    }
  }
  if (values.size() != 16)
    throw std::runtime_error(path + ": expected a 4x4 matrix (16 numbers), found " +
                             std::to_string(values.size()));
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) M(r, c) = values[static_cast<std::size_t>(4 * r + c)];
  if (!M.allFinite()) throw std::runtime_error(path + ": the matrix has non-finite values");
  if ((M.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9)
    throw std::runtime_error(path + ": the last row is not 0 0 0 1");
  const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-3 ||
      R.determinant() < 0.0)
    throw std::runtime_error(path + ": the 3x3 block is not a rotation");
  // The nearest rotation (polar decomposition), so that poses composed from it stay rigid.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Pose3d T = Pose3d::Identity();
  T.linear() = svd.matrixU() * svd.matrixV().transpose();
  T.translation() = M.topRightCorner<3, 1>();
  return T;
}

void write_rigid_transform(const std::string& path, const Pose3d& T, const std::string& comment) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write");
  std::istringstream lines(comment);
  std::string line;
  while (std::getline(lines, line)) out << "# " << line << "\n";
  const Eigen::Matrix4d M = T.matrix();
  for (int r = 0; r < 4; ++r) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g %.17g\n", M(r, 0), M(r, 1), M(r, 2), M(r, 3));
    out << buf;
  }
  if (!out) throw std::runtime_error(path + ": write failed");
}

std::vector<service::StampedPose> transform_poses(const std::vector<service::StampedPose>& poses,
                                                  const Pose3d& T_out_in) {
  std::vector<service::StampedPose> out = poses;
  for (auto& p : out) p.T_map_cam = T_out_in * p.T_map_cam;
  return out;
}

}  // namespace raymcl::recording
