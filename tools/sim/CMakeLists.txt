# raymcl-sim: RGB-D simulator (SPEC §5): depth + colour with Kinect noise, VO and ground truth
# from a mesh, to an LCM log, the live bus, a TUM RGB-D folder or PCD clouds.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
find_package(ZLIB REQUIRED)
find_package(Boost REQUIRED COMPONENTS program_options)
add_executable(raymcl-sim
  main.cpp
  sim_options.cpp
  segment_clearance.cpp
  free_space_planner.cpp
  handheld_wobble.cpp
  path_generator.cpp
  vo_simulator.cpp
  ground_truth.cpp
  lcm_output.cpp
  tum_dataset_writer.cpp
  pcd_writer.cpp
  progress_bar.cpp)
target_include_directories(raymcl-sim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(raymcl-sim PRIVATE raymcl::core raymcl::simulation raymcl::mesh_io raymcl::service raymcl::tools_common raymcl::lcmtypes lcm::lcm
                      opencv_core opencv_imgcodecs ZLIB::ZLIB Boost::program_options)
