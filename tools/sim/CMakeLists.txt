# raymcl-sim: RGB-D simulator (README.md "Programs"): depth + colour with Kinect noise, VO and ground truth
# from a mesh, to an LCM log, the live bus, a TUM RGB-D folder or PCD clouds. The parts are the
# raymcl_sim_tool library (unit-tested in tests/tools/sim/); main.cpp only parses and reports.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
find_package(ZLIB REQUIRED)
find_package(Boost REQUIRED COMPONENTS program_options)
add_library(raymcl_sim_tool STATIC
  sim_options.cpp
  platform.cpp
  motion_profile.cpp
  segment_clearance.cpp
  free_space_planner.cpp
  walk_space.cpp
  planar_walk.cpp
  handheld_wobble.cpp
  kidnap.cpp
  path_generator.cpp
  sim_trajectory.cpp
  path_proximity.cpp
  world_object.cpp
  furniture_boxes.cpp
  world_builder.cpp
  vo_dropout_bursts.cpp
  vo_simulator.cpp
  vo_noise_flags.cpp
  wheel_odometry.cpp
  wheel_odometry_flags.cpp
  number_list.cpp
  run_info.cpp
  ground_truth.cpp
  lcm_output.cpp
  paced_writer.cpp
  tum_dataset_writer.cpp
  pcd_writer.cpp
  sensor_rig.cpp
  simulation.cpp)
add_library(raymcl::sim_tool ALIAS raymcl_sim_tool)
# The box-list reader of raymcl-map (--move-furniture reads the same files it extrudes).
find_package(yaml-cpp REQUIRED)
target_sources(raymcl_sim_tool PRIVATE ${CMAKE_SOURCE_DIR}/tools/map/box_list_io.cpp
               ${CMAKE_SOURCE_DIR}/tools/map/yaml_fields.cpp)
target_include_directories(raymcl_sim_tool PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           PRIVATE ${CMAKE_SOURCE_DIR}/tools/map)
target_link_libraries(raymcl_sim_tool PUBLIC raymcl::core raymcl::simulation raymcl::mesh_io
                      raymcl::service raymcl::tools_common raymcl::lcmtypes lcm::lcm
                      PRIVATE opencv_core opencv_imgcodecs ZLIB::ZLIB Boost::program_options yaml-cpp)
add_executable(raymcl-sim main.cpp)
target_link_libraries(raymcl-sim PRIVATE raymcl::sim_tool)
