#pragma once
/// \file test_support.hpp
/// Helpers shared by tests: synthetic scenes and paths to test data.
#include <cstdlib>
#include <cstring>
#include <string>

#include "raymcl/mesh_io.hpp"

/// Skips a test that cannot run here — or, under CI=true, fails it: CI runs everything but what
/// needs hardware or ../shared/data (RAYMCL_SKIP_ALLOWED), so a missing package, a network
/// namespace that cannot be made or a tool that was not built is a CI failure, not a quiet pass.
#define RAYMCL_SKIP_UNLESS_CI(reason)                                                  \
  do {                                                                                 \
    if (raymcl::test::running_in_ci()) FAIL() << "needed in CI (CI=true): " << reason; \
    GTEST_SKIP() << reason;                                                            \
  } while (false)

/// A skip CI accepts too: the test needs hardware CI cannot have, or ../shared/data.
#define RAYMCL_SKIP_ALLOWED(reason) GTEST_SKIP() << reason

namespace raymcl::test {

/// True when the environment says CI=true (.ci/run sets it).
inline bool running_in_ci() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && std::strcmp(ci, "true") == 0;
}

/// Axis-aligned box room [0,sx]×[0,sy]×[0,sz] with inward-facing walls, floor and ceiling
/// (raymcl::make_box_room at the origin).
TriangleMesh box_room(double sx, double sy, double sz);

/// Directory of ../shared/data, or empty when it is absent (tests then GTEST_SKIP()).
std::string shared_data_dir();

/// A file of ../shared/data (e.g. "willow_garage.ply"), or empty when it is absent.
std::string shared_data_file(const std::string& name);

/// A fresh temporary directory under the build tree for one test.
std::string temp_dir(const std::string& name);

}  // namespace raymcl::test
