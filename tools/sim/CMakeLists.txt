# raymcl-sim: RGB-D simulator (SPEC §5): depth + colour with Kinect noise, VO and ground truth
# from a mesh, to an LCM log, the live bus, a TUM RGB-D folder or PCD clouds.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
find_package(ZLIB REQUIRED)
find_package(Boost REQUIRED COMPONENTS program_options)

# raymcl_sim_messages: the messages a recording's log carries besides its frames — ground truth
# (GROUND_TRUTH body poses), simulated VO from true motion — and the log writer; shared with
# raymcl-import, which makes logs of real recordings the same way.
add_library(raymcl_sim_messages STATIC ground_truth.cpp vo_simulator.cpp vo_noise_flags.cpp
            lcm_output.cpp)
add_library(raymcl::sim_messages ALIAS raymcl_sim_messages)
target_include_directories(raymcl_sim_messages PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(raymcl_sim_messages PUBLIC raymcl::core raymcl::lcmtypes Boost::program_options
                      PRIVATE raymcl::simulation lcm::lcm)

add_executable(raymcl-sim
  main.cpp
  sim_options.cpp
  segment_clearance.cpp
  free_space_planner.cpp
  handheld_wobble.cpp
  path_generator.cpp
  tum_dataset_writer.cpp
  pcd_writer.cpp)
target_include_directories(raymcl-sim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(raymcl-sim PRIVATE raymcl::core raymcl::simulation raymcl::mesh_io raymcl::service
                      raymcl::lcmtypes raymcl::sim_messages raymcl::tools_common lcm::lcm opencv_core
                      opencv_imgcodecs ZLIB::ZLIB Boost::program_options)
