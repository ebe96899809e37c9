#pragma once
/// \file json_text.hpp
/// JSON literals for the tools' machine-readable outputs (raymcl-bench lines, raymcl-eval runs).
#include <string>

namespace raymcl::tools {

/// A JSON string literal: quotes, backslashes, \n and \t escaped, other control characters as
/// \u00XX (paths may hold any of them).
std::string json_string(const std::string& s);

/// `x` printed with `format`, or null when it is not finite (JSON has no NaN or infinity).
std::string json_number(double x, const char* format = "%.6g");

}  // namespace raymcl::tools
