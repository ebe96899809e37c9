#include "number_list.hpp"

#include <cmath>
#include <sstream>

#include "usage_error.hpp"

namespace raymcl::sim {

using tools::UsageError;

std::vector<double> parse_numbers(const std::string& flag, const std::string& text,
                                  std::size_t min_count, std::size_t max_count) {
  std::vector<double> values;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || !std::isfinite(v))
      throw UsageError("--" + flag + ": '" + item + "' is not a number");
    values.push_back(v);
  }
  if (values.size() < min_count || values.size() > max_count) {
    const std::string expected =
        min_count == max_count ? std::to_string(min_count)
                               : std::to_string(min_count) + " to " + std::to_string(max_count);
    throw UsageError("--" + flag + ": expected " + expected + " comma-separated numbers, got '" +
                     text + "'");
  }
  return values;
}

}  // namespace raymcl::sim
