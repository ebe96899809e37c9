#pragma once
/// \file text_format.hpp
/// printf-style formatting into a std::string, for the tools' tables, labels and numbers.
#include <cstddef>
#include <cstdio>
#include <string>

namespace raymcl::tools {

/// std::snprintf(fmt, args...) as a string, of any length.
template <class... Args>
std::string format(const char* fmt, Args... args) {
  char buffer[256];
  const int n = std::snprintf(buffer, sizeof buffer, fmt, args...);
  if (n < 0) return {};
  const auto length = static_cast<std::size_t>(n);
  if (length < sizeof buffer) return std::string(buffer, length);
  // Longer than the buffer: print again into a string of the exact size.
  std::string out(length, '\0');
  std::snprintf(out.data(), length + 1, fmt, args...);
  return out;
}

}  // namespace raymcl::tools
