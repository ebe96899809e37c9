# raymcl-openni2: OpenNI2 camera or .oni recording -> KINECT_FRAME (README.md "Programs"). Debian 12 ships
# OpenNI2 (libopenni2-dev) without a CMake config or pkg-config file: headers in
# /usr/include/openni2, library libOpenNI2.so.
find_path(OPENNI2_INCLUDE_DIR NAMES OpenNI.h PATH_SUFFIXES openni2)
find_library(OPENNI2_LIBRARY NAMES OpenNI2)
find_package(OpenCV QUIET COMPONENTS core imgproc imgcodecs)
if(NOT OPENNI2_INCLUDE_DIR OR NOT OPENNI2_LIBRARY)
  message(STATUS "raymcl-openni2: OpenNI2 not found (install libopenni2-dev, or set OPENNI2_INCLUDE_DIR and OPENNI2_LIBRARY); skipping")
  return()
endif()
if(NOT OpenCV_FOUND)
  message(STATUS "raymcl-openni2: OpenCV (core imgproc imgcodecs) not found; skipping")
  return()
endif()
message(STATUS "raymcl-openni2: OpenNI2 ${OPENNI2_LIBRARY} (headers in ${OPENNI2_INCLUDE_DIR})")

find_package(Boost REQUIRED COMPONENTS program_options)
add_executable(raymcl-openni2
  main.cpp
  openni2_options.cpp
  openni2_camera.cpp
  frame_pairer.cpp
  timestamp_mapper.cpp
  rate_throttle.cpp
  oni_cropping_repair.cpp
  jpeg_encoder.cpp
  frame_output.cpp)
# OpenNI2's headers are not ours to keep -Wall -Wextra clean.
target_include_directories(raymcl-openni2 SYSTEM PRIVATE ${OPENNI2_INCLUDE_DIR} ${OpenCV_INCLUDE_DIRS})
target_include_directories(raymcl-openni2 PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(raymcl-openni2 PRIVATE raymcl::service raymcl::tools_common raymcl::lcmtypes lcm::lcm ${OPENNI2_LIBRARY}
                      opencv_core opencv_imgproc opencv_imgcodecs Boost::program_options)
