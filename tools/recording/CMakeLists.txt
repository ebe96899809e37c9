# raymcl_recording: posed depth frames out of RGB-D recordings — 7-Scenes and TUM RGB-D folders,
# LCM logs with a TUM pose file — and rigid-transform files; shared by raymcl-map (fuse,
# transform-poses) and raymcl-import.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs imgproc)
find_package(ZLIB REQUIRED)
find_package(Boost REQUIRED COMPONENTS program_options)
add_library(raymcl_recording STATIC
  frame_selection.cpp
  frame_reader.cpp
  depth_png.cpp
  colour_image_file.cpp
  rigid_transform_file.cpp
  seven_scenes_reader.cpp
  tum_folder_reader.cpp
  log_frame_reader.cpp
  recording_source.cpp)
add_library(raymcl::recording ALIAS raymcl_recording)
target_include_directories(raymcl_recording PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(raymcl_recording SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(raymcl_recording PUBLIC raymcl::core raymcl::service Boost::program_options
                      PRIVATE lcm::lcm opencv_core opencv_imgcodecs opencv_imgproc ZLIB::ZLIB)
