#pragma once
/// \file png_file.hpp
/// Writing a figure to a PNG file. Header-only, so that the common library itself does not link
/// OpenCV: only the tools that draw (and link OpenCV) include it.
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <string>

namespace raymcl::tools {

/// Writes `image` to `path`; throws std::runtime_error naming the path when it cannot.
inline void save_png(const std::string& path, const cv::Mat& image) {
  bool ok = false;
  try {
    ok = cv::imwrite(path, image);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok) throw std::runtime_error(path + ": cannot write PNG");
}

}  // namespace raymcl::tools
