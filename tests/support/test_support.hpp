#pragma once
/// \file test_support.hpp
/// Helpers shared by tests: synthetic scenes and paths to test data.
#include <string>

#include "raymcl/mesh_io.hpp"

namespace raymcl::test {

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
