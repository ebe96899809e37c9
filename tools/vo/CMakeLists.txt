# raymcl-vo: visual odometry with OpenCV's RGB-D odometry (opencv_contrib rgbd, Debian
# libopencv-contrib-dev) -> fovis.update_t (README.md "Programs").
find_package(OpenCV QUIET COMPONENTS core imgproc imgcodecs rgbd)
if(NOT OpenCV_FOUND)
  message(STATUS "raymcl-vo: OpenCV with the contrib rgbd module not found (install libopencv-contrib-dev); skipping")
  return()
endif()
find_package(Boost REQUIRED COMPONENTS program_options)
add_executable(raymcl-vo
  main.cpp
  vo_options.cpp
  vo_pipeline.cpp
  visual_odometry.cpp
  alignment_quality.cpp
  photometric_alignment.cpp
  surface_normals.cpp
  velocity_filter.cpp
  odometry_method.cpp
  vo_update_message.cpp)
target_include_directories(raymcl-vo SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_include_directories(raymcl-vo PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(raymcl-vo PRIVATE raymcl::service raymcl::recording raymcl::tools_common raymcl::lcmtypes lcm::lcm
                      opencv_core opencv_imgproc opencv_imgcodecs opencv_rgbd Boost::program_options)
