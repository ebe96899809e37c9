#pragma once
/// \file fuzz_common.hpp
/// Shared bits of the libFuzzer targets (tests/fuzz/README.md). Each fuzz_<name>.cpp defines
/// LLVMFuzzerTestOneInput; built with -fsanitize=fuzzer under RAYMCL_FUZZ (clang), or linked
/// with replay_main.cpp into fuzz_replay_<name> so that a normal ctest replays the seed and
/// regression corpora on every build.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

namespace raymcl::fuzz {

/// A property the code promises was broken: print it and abort, so that libFuzzer (and the
/// replay runner) report the input as a crash.
[[noreturn]] inline void violated(const std::string& what) {
  std::fprintf(stderr, "fuzz property violated: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

inline void require(bool ok, const std::string& what) {
  if (!ok) violated(what);
}

/// True when `message` starts with `prefix` (errors must name their file).
inline bool starts_with(std::string_view message, std::string_view prefix) {
  return message.substr(0, prefix.size()) == prefix;
}

}  // namespace raymcl::fuzz
