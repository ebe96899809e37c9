#include "raymcl/camera_model.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace raymcl {

namespace {

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return {};
  const auto last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

/// Parses a whole field as a finite double; false on anything else ("1.5x", "", "nan").
bool parse_double(const std::string& field, double& value) {
  const char* begin = field.data();
  const char* end = begin + field.size();
  if (begin != end && *begin == '+') ++begin;  // from_chars rejects a leading '+'.
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  return ec == std::errc() && ptr == end && begin != end && std::isfinite(value);
}

}  // namespace

Intrinsics Intrinsics::parse(const std::string& text) {
  static const char* const kNames[6] = {"W", "H", "FX", "FY", "CX", "CY"};
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    fields.push_back(
        trim(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (fields.size() != 6) {
    throw std::invalid_argument(
        "intrinsics: expected W,H,FX,FY,CX,CY (6 comma-separated numbers), got " +
        std::to_string(fields.size()) + " field(s) in '" + text + "'");
  }
  double v[6];
  for (int i = 0; i < 6; ++i) {
    const bool is_size = i < 2, is_focal = i == 2 || i == 3;
    const bool ok = parse_double(fields[i], v[i]) &&
                    (!is_size || (v[i] >= 1 && v[i] <= 1e6 && v[i] == std::floor(v[i]))) &&
                    (!is_focal || v[i] > 0);
    if (!ok) {
      const char* what = is_size    ? "a positive integer"
                         : is_focal ? "a positive number"
                                    : "a number";
      throw std::invalid_argument(std::string("intrinsics: ") + kNames[i] + " must be " + what +
                                  ", got '" + fields[i] + "'");
    }
  }
  Intrinsics k;
  k.width = static_cast<int>(v[0]);
  k.height = static_cast<int>(v[1]);
  k.fx = v[2];
  k.fy = v[3];
  k.cx = v[4];
  k.cy = v[5];
  return k;
}

Intrinsics Intrinsics::scaled(int w, int h) const {
  if (w < 1 || h < 1) throw std::invalid_argument("Intrinsics::scaled: size must be positive");
  const double sx = static_cast<double>(w) / width, sy = static_cast<double>(h) / height;
  Intrinsics k;
  k.width = w;
  k.height = h;
  k.fx = fx * sx;
  k.fy = fy * sy;
  // Pixel i of the result must look through full-res u = (i + 0.5)/sx − 0.5:
  // (i − cx')/fx' = (u − cx)/fx  ⇒  cx' = sx·(cx + 0.5) − 0.5.
  k.cx = sx * (cx + 0.5) - 0.5;
  k.cy = sy * (cy + 0.5) - 0.5;
  return k;
}

DecimatedCamera::DecimatedCamera(const Intrinsics& full, const DecimationOptions& options)
    : full_(full), options_(options) {
  if (full.width < 1 || full.height < 1 || !(full.fx > 0) || !(full.fy > 0))
    throw std::invalid_argument(
        "DecimatedCamera: full-resolution intrinsics need positive size and focal lengths");
  if (options.width < 1 || options.height < 1 || options.width > full.width ||
      options.height > full.height)
    throw std::invalid_argument(
        "DecimatedCamera: decimated size must be between 1 and the full size");
  if (options.window < 1 || options.window % 2 == 0)
    throw std::invalid_argument("DecimatedCamera: window must be a positive odd number");
  decimated_ = full.scaled(options.width, options.height);
  rays_.reserve(pixel_count());
  centre_u_.resize(options.width);
  centre_v_.resize(options.height);
  const double step_u = static_cast<double>(full.width) / options.width;
  const double step_v = static_cast<double>(full.height) / options.height;
  // Nearest full-res pixel to the centre (i + 0.5)·step − 0.5, ties rounded up: floor(centre +
  // 0.5).
  for (int i = 0; i < options.width; ++i)
    centre_u_[i] = std::clamp(static_cast<int>(std::floor((i + 0.5) * step_u)), 0, full.width - 1);
  for (int j = 0; j < options.height; ++j)
    centre_v_[j] = std::clamp(static_cast<int>(std::floor((j + 0.5) * step_v)), 0, full.height - 1);
  for (int j = 0; j < options.height; ++j)
    for (int i = 0; i < options.width; ++i) rays_.push_back(decimated_.ray(i, j));
}

void DecimatedCamera::decimate(const std::uint16_t* depth_mm, double d_min, double d_max,
                               std::vector<float>& depth_m) const {
  if (depth_mm == nullptr)
    throw std::invalid_argument("DecimatedCamera::decimate: null depth image");
  depth_m.resize(pixel_count());
  // Valid range in integer millimetres (0 = no return is always invalid).
  const double lo = std::max(1.0, std::ceil(d_min * 1000.0 - 1e-9));
  const double hi = std::min(65535.0, std::floor(d_max * 1000.0 + 1e-9));
  const int r = options_.window / 2;
  std::vector<std::uint16_t> window;
  window.reserve(static_cast<std::size_t>(options_.window) * options_.window);
  for (int j = 0; j < options_.height; ++j) {
    const int v0 = std::max(0, centre_v_[j] - r), v1 = std::min(full_.height - 1, centre_v_[j] + r);
    for (int i = 0; i < options_.width; ++i) {
      const int u0 = std::max(0, centre_u_[i] - r),
                u1 = std::min(full_.width - 1, centre_u_[i] + r);
      window.clear();
      for (int v = v0; v <= v1; ++v) {
        const std::uint16_t* row = depth_mm + static_cast<std::size_t>(v) * full_.width;
        for (int u = u0; u <= u1; ++u)
          if (row[u] >= lo && row[u] <= hi) window.push_back(row[u]);
      }
      float d = std::numeric_limits<float>::quiet_NaN();
      if (!window.empty()) {
        // Lower median for even counts: always a measured depth, never a blend across an edge.
        const auto mid = window.begin() + (window.size() - 1) / 2;
        std::nth_element(window.begin(), mid, window.end());
        d = static_cast<float>(*mid) * 0.001f;
      }
      depth_m[static_cast<std::size_t>(j) * options_.width + i] = d;
    }
  }
}

}  // namespace raymcl
