#include "depth_png.hpp"

#include <zlib.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

namespace raymcl::recording {

namespace {

std::uint32_t big_endian_u32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         std::uint32_t{p[3]};
}

constexpr std::uint8_t kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

}  // namespace

std::vector<std::uint8_t> read_file_bytes(const std::string& path) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) throw std::runtime_error(path + ": missing");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot read");
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                  std::istreambuf_iterator<char>());
  if (in.bad()) throw std::runtime_error(path + ": cannot read");
  return bytes;
}

std::string png_structure_problem(const std::vector<std::uint8_t>& bytes) {
  if (bytes.size() < 8 || !std::equal(kPngSignature, kPngSignature + 8, bytes.begin()))
    return "not a PNG file";
  // PNG chunks: 4-byte length, 4-byte type, data, CRC-32 over type and data (PNG spec §5.3).
  std::size_t at = 8;
  bool first = true;
  while (true) {
    if (bytes.size() - at < 12) return "truncated (no IEND chunk)";
    const std::uint32_t length = big_endian_u32(&bytes[at]);
    if (length > bytes.size() - at - 12) return "truncated (a chunk runs past the end)";
    const std::string type(reinterpret_cast<const char*>(&bytes[at + 4]), 4);
    if (first && (type != "IHDR" || length != 13)) return "no IHDR chunk first";
    first = false;
    const uLong crc = crc32(crc32(0L, Z_NULL, 0), &bytes[at + 4], length + 4);
    if (crc != big_endian_u32(&bytes[at + 8 + length])) return "chunk " + type + " fails its CRC";
    at += 12 + length;
    if (type == "IEND") return "";
  }
}

service::DepthImage read_depth_png(const std::string& path, const DepthPngFormat& format,
                                   int expect_width, int expect_height) {
  const std::vector<std::uint8_t> bytes = read_file_bytes(path);
  if (const std::string problem = png_structure_problem(bytes); !problem.empty())
    throw std::runtime_error(path + ": " + problem);
  // IHDR (right after the signature and its 8-byte chunk header): width, height, bit depth,
  // colour type (0 = greyscale).
  const int bit_depth = bytes[24], colour_type = bytes[25];
  if (bit_depth != 16 || colour_type != 0)
    throw std::runtime_error(path + ": a " + std::to_string(bit_depth) +
                             "-bit PNG of colour type " + std::to_string(colour_type) +
                             ", not a 16-bit greyscale depth image");
  cv::Mat image;
  try {
    const cv::Mat buffer(1, static_cast<int>(bytes.size()), CV_8UC1,
                         const_cast<std::uint8_t*>(bytes.data()));
    image = cv::imdecode(buffer, cv::IMREAD_ANYDEPTH);
  } catch (const cv::Exception&) {
    image.release();
  }
  if (image.empty() || image.type() != CV_16UC1)
    throw std::runtime_error(path + ": cannot decode the PNG");
  if (expect_width > 0 && (image.cols != expect_width || image.rows != expect_height))
    throw std::runtime_error(path + ": " + std::to_string(image.cols) + "x" +
                             std::to_string(image.rows) + " pixels, expected " +
                             std::to_string(expect_width) + "x" + std::to_string(expect_height) +
                             " (the intrinsics' size)");
  service::DepthImage out;
  out.width = image.cols;
  out.height = image.rows;
  out.depth_mm.resize(static_cast<std::size_t>(out.width) * out.height);
  const double mm_per_unit = 1000.0 / format.units_per_metre;
  for (int v = 0; v < image.rows; ++v) {
    const auto* row = image.ptr<std::uint16_t>(v);
    std::uint16_t* dst = out.depth_mm.data() + static_cast<std::size_t>(v) * out.width;
    for (int u = 0; u < image.cols; ++u) {
      const std::uint16_t raw = row[u];
      const double mm = raw * mm_per_unit;
      const bool no_return = raw == 0 || (format.max_is_no_return && raw == 65535) || mm > 65535.0;
      dst[u] = no_return ? 0 : static_cast<std::uint16_t>(std::lround(mm));
    }
  }
  return out;
}

}  // namespace raymcl::recording
