#include "colour_image_file.hpp"

#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "depth_png.hpp"

namespace raymcl::recording {

bool is_complete_jpeg(const std::vector<std::uint8_t>& bytes) {
  const std::size_t n = bytes.size();
  return n >= 4 && bytes[0] == 0xff && bytes[1] == 0xd8 && bytes[n - 2] == 0xff &&
         bytes[n - 1] == 0xd9;
}

bool decode_colour_bytes(const std::uint8_t* data, std::size_t size, service::RgbImage& out) {
  if (size > static_cast<std::size_t>(std::numeric_limits<int>::max())) return false;
  cv::Mat bgr;
  try {
    const cv::Mat buffer(1, static_cast<int>(size), CV_8UC1, const_cast<std::uint8_t*>(data));
    bgr = cv::imdecode(buffer, cv::IMREAD_COLOR);
  } catch (const cv::Exception&) {
    return false;
  }
  if (bgr.empty() || bgr.type() != CV_8UC3) return false;
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  out.width = rgb.cols;
  out.height = rgb.rows;
  out.rgb.assign(rgb.data, rgb.data + rgb.total() * 3);  // Freshly allocated: continuous.
  return true;
}

service::JpegDecoder opencv_jpeg_decoder() { return decode_colour_bytes; }

service::RgbImage read_colour_image(const std::string& path) {
  const std::vector<std::uint8_t> bytes = read_file_bytes(path);
  const bool jpeg = bytes.size() >= 2 && bytes[0] == 0xff && bytes[1] == 0xd8;
  if (jpeg && !is_complete_jpeg(bytes)) throw std::runtime_error(path + ": truncated JPEG");
  if (!jpeg) {
    if (const std::string problem = png_structure_problem(bytes); !problem.empty())
      throw std::runtime_error(path + ": " + problem + " (expected a PNG or JPEG colour image)");
  }
  service::RgbImage out;
  if (!decode_colour_bytes(bytes.data(), bytes.size(), out))
    throw std::runtime_error(path + ": cannot decode the colour image");
  return out;
}

}  // namespace raymcl::recording
