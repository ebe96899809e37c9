#include "occupancy_map_io.hpp"

#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "yaml_fields.hpp"

namespace raymcl::map_tool {

namespace {

// Header and ascii-raster tokenizer: whitespace-separated, '#' comments to end of line.
class PgmTokens {
 public:
  PgmTokens(const std::string& path, const std::string& data) : path_(path), data_(data) {}

  std::string word() {
    skip_space();
    const std::size_t start = pos_;
    while (pos_ < data_.size() && !std::isspace(static_cast<unsigned char>(data_[pos_]))) ++pos_;
    return data_.substr(start, pos_ - start);
  }

  long number(const char* what) {
    const std::string w = word();
    if (w.empty()) fail(std::string("truncated: missing ") + what);
    long value = 0;
    for (char c : w) {
      if (!std::isdigit(static_cast<unsigned char>(c)))
        fail(std::string("bad ") + what + " '" + w + "'");
      value = value * 10 + (c - '0');
      if (value > 1'000'000'000L) fail(std::string(what) + " too large");
    }
    return value;
  }

  // P5: exactly one whitespace byte separates maxval from the raster.
  std::size_t raster_start() {
    if (pos_ >= data_.size()) fail("truncated: no pixel data");
    return pos_ + 1;
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(path_ + ": " + what);
  }

 private:
  void skip_space() {
    while (pos_ < data_.size()) {
      const char c = data_[pos_];
      if (c == '#') {
        while (pos_ < data_.size() && data_[pos_] != '\n') ++pos_;
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        ++pos_;
      } else {
        break;
      }
    }
  }

  const std::string& path_;
  const std::string& data_;
  std::size_t pos_ = 0;
};

std::string read_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw std::runtime_error(path + ": no such file");
  if (std::filesystem::is_directory(path, ec)) throw std::runtime_error(path + ": is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

GrayImage read_pgm(const std::string& path) {
  const std::string data = read_file(path);
  PgmTokens tokens(path, data);
  const std::string magic = tokens.word();
  if (magic != "P5" && magic != "P2")
    tokens.fail("not a PGM image (magic '" + magic.substr(0, 8) + "', expected P5 or P2)");
  const long width = tokens.number("width");
  const long height = tokens.number("height");
  const long maxval = tokens.number("maxval");
  if (width <= 0 || height <= 0) tokens.fail("image size must be positive");
  if (width * height > 400'000'000L) tokens.fail("image too large");
  if (maxval <= 0 || maxval > 255)
    tokens.fail("maxval " + std::to_string(maxval) + " unsupported (8-bit PGM only, 1..255)");

  GrayImage image;
  image.width = static_cast<int>(width);
  image.height = static_cast<int>(height);
  const std::size_t n = static_cast<std::size_t>(width) * height;
  image.pixels.resize(n);
  // Scale to 0..255 so the thresholds mean the same for any maxval.
  auto scaled = [&](long v) {
    return static_cast<std::uint8_t>(maxval == 255 ? v : (v * 255 + maxval / 2) / maxval);
  };
  if (magic == "P5") {
    const std::size_t start = tokens.raster_start();
    if (data.size() < start + n)
      tokens.fail("truncated pixel data (" +
                  std::to_string(data.size() - std::min(start, data.size())) + " of " +
                  std::to_string(n) + " bytes)");
    for (std::size_t i = 0; i < n; ++i) {
      const long v = static_cast<unsigned char>(data[start + i]);
      if (v > maxval) tokens.fail("pixel " + std::to_string(i) + " exceeds maxval");
      image.pixels[i] = scaled(v);
    }
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      const long v = tokens.number("pixel value");
      if (v > maxval) tokens.fail("pixel " + std::to_string(i) + " exceeds maxval");
      image.pixels[i] = scaled(v);
    }
  }
  return image;
}

MapYaml read_map_yaml(const std::string& path) {
  const YAML::Node root = load_yaml_mapping(path);
  const YamlFields f(path, root);
  MapYaml yaml;
  const std::string image = f.required_string("image");
  const std::filesystem::path image_path(image);
  yaml.image =
      image_path.is_absolute()
          ? image
          : (std::filesystem::path(path).parent_path() / image_path).lexically_normal().string();
  yaml.resolution = f.required_number("resolution");
  if (!(yaml.resolution > 0.0) || !std::isfinite(yaml.resolution))
    f.fail("resolution", "must be a positive number");
  const std::vector<double> origin = f.required_numbers("origin", 3);
  yaml.origin = Eigen::Vector3d(origin[0], origin[1], origin[2]);
  yaml.negate = f.optional_flag("negate", false);
  yaml.occupied_thresh = f.optional_number("occupied_thresh", yaml.occupied_thresh);
  yaml.free_thresh = f.optional_number("free_thresh", yaml.free_thresh);
  if (!(yaml.occupied_thresh >= 0.0 && yaml.occupied_thresh <= 1.0))
    f.fail("occupied_thresh", "must be within [0, 1]");
  if (!(yaml.free_thresh >= 0.0 && yaml.free_thresh <= yaml.occupied_thresh))
    f.fail("free_thresh", "must be within [0, occupied_thresh]");
  const std::string mode = f.optional_string("mode", "trinary");
  // "scale" differs from "trinary" only in the values of unknown cells, which we don't keep.
  if (mode != "trinary" && mode != "scale")
    f.fail("mode", "'" + mode + "' is not supported (trinary or scale)");
  return yaml;
}

OccupancyGrid to_occupancy_grid(const GrayImage& image, const MapYaml& yaml) {
  if (image.width <= 0 || image.height <= 0 ||
      image.pixels.size() != static_cast<std::size_t>(image.width) * image.height)
    throw std::invalid_argument("to_occupancy_grid: inconsistent image");
  OccupancyGrid grid =
      OccupancyGrid::filled(image.width, image.height, yaml.resolution, OccupancyGrid::kUnknown);
  grid.origin = yaml.origin.head<2>();
  grid.origin_yaw = yaml.origin.z();
  for (int row = 0; row < image.height; ++row) {
    const int y = image.height - 1 - row;  // image row 0 is the top: the largest map y
    for (int x = 0; x < image.width; ++x) {
      const double v = image.pixels[static_cast<std::size_t>(row) * image.width + x];
      const double p = yaml.negate ? v / 255.0 : (255.0 - v) / 255.0;
      grid.at(x, y) = p > yaml.occupied_thresh ? OccupancyGrid::kOccupied
                      : p < yaml.free_thresh   ? OccupancyGrid::kFree
                                               : OccupancyGrid::kUnknown;
    }
  }
  return grid;
}

OccupancyGrid load_occupancy_map(const std::string& yaml_path) {
  const MapYaml yaml = read_map_yaml(yaml_path);
  return to_occupancy_grid(read_pgm(yaml.image), yaml);
}

}  // namespace raymcl::map_tool
