# raymcl-sim: RGB-D simulator (SPEC §5): depth + colour with Kinect noise, VO and ground truth
# from a mesh, to an LCM log, the live bus, a TUM RGB-D folder or PCD clouds. The parts are the
# raymcl_sim_tool library (unit-tested in tests/tools/sim/); main.cpp only parses and reports.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
find_package(ZLIB REQUIRED)
find_package(Boost REQUIRED COMPONENTS program_options)
add_library(raymcl_sim_tool STATIC
  sim_options.cpp
  segment_clearance.cpp
  free_space_planner.cpp
  handheld_wobble.cpp
  path_generator.cpp
  sim_trajectory.cpp
  vo_simulator.cpp
  ground_truth.cpp
  lcm_output.cpp
  tum_dataset_writer.cpp
  pcd_writer.cpp
  simulation.cpp)
add_library(raymcl::sim_tool ALIAS raymcl_sim_tool)
target_include_directories(raymcl_sim_tool PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(raymcl_sim_tool PUBLIC raymcl::core raymcl::simulation raymcl::mesh_io
                      raymcl::service raymcl::tools_common raymcl::lcmtypes lcm::lcm
                      PRIVATE opencv_core opencv_imgcodecs ZLIB::ZLIB Boost::program_options)
add_executable(raymcl-sim main.cpp)
target_link_libraries(raymcl-sim PRIVATE raymcl::sim_tool)
