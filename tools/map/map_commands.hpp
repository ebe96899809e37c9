#pragma once
/// \file map_commands.hpp
/// raymcl-map's subcommands beyond info/convert/extrude, each in its own file; every one takes
/// the arguments after its name and returns the exit code (errors are thrown: UsageError for a
/// bad command line, std::runtime_error naming the file for a bad file).
#include <string>
#include <vector>

namespace raymcl::map_tool {

/// `fuse`: posed depth frames → a mesh by TSDF fusion (fuse_command.cpp).
int run_fuse(const std::vector<std::string>& args);

/// `simplify IN OUT`: quadric decimation with its error and ray-casting speed
/// (simplify_command.cpp).
int run_simplify(const std::vector<std::string>& args);

/// `transform-poses IN.tum OUT.tum`: a trajectory into a fused map's frame or onto a true start
/// (transform_poses_command.cpp).
int run_transform_poses(const std::vector<std::string>& args);

/// Re-runs the program with OMP_WAIT_POLICY=PASSIVE when it is unset (fuse_command.cpp says why).
/// Returns only when it did not re-run (already set, or exec failed).
void reexec_with_passive_openmp(char** argv);

}  // namespace raymcl::map_tool
