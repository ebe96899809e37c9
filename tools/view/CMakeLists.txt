# raymcl-view: pictures of a localization run (README.md "Programs"): measured vs simulated depth of a frame,
# and a top-down map slice with trajectories and the particle cloud.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_executable(raymcl-view
  main.cpp
  view_options.cpp
  canvas.cpp
  depth_view.cpp
  frame_replay.cpp
  map_view.cpp
  particles_log.cpp)
target_include_directories(raymcl-view PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${OpenCV_INCLUDE_DIRS})
target_link_libraries(raymcl-view PRIVATE raymcl::service raymcl::tools_common raymcl::map_slice lcm::lcm ${OpenCV_LIBS})
