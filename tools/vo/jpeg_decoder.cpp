#include "jpeg_decoder.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <limits>

namespace raymcl::vo {

service::JpegDecoder opencv_jpeg_decoder() {
  return [](const std::uint8_t* data, std::size_t size, service::RgbImage& out) {
    if (size > static_cast<std::size_t>(std::numeric_limits<int>::max())) return false;
    const cv::Mat buffer(1, static_cast<int>(size), CV_8UC1, const_cast<std::uint8_t*>(data));
    const cv::Mat bgr = cv::imdecode(buffer, cv::IMREAD_COLOR);
    if (bgr.empty() || bgr.type() != CV_8UC3) return false;
    cv::Mat rgb(bgr.rows, bgr.cols, CV_8UC3);
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    out.width = rgb.cols;
    out.height = rgb.rows;
    out.rgb.assign(rgb.data, rgb.data + rgb.total() * 3);  // continuous: freshly allocated
    return true;
  };
}

}  // namespace raymcl::vo
