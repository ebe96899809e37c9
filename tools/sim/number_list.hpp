#pragma once
/// \file number_list.hpp
/// Comma-separated numbers of a command-line flag (--mount X,Y,Z,R,P,Y, --vo-drift S,Y, ...).
#include <cstddef>
#include <string>
#include <vector>

namespace raymcl::sim {

/// The numbers of `text` ("1,2.5,-3"), between min_count and max_count of them. Throws
/// tools::UsageError naming --flag for a bad number or a wrong count.
std::vector<double> parse_numbers(const std::string& flag, const std::string& text,
                                  std::size_t min_count, std::size_t max_count);

}  // namespace raymcl::sim
