# raymcl-bench: per-stage timing of whole filter steps (README.md "Programs", Fallon et al. figs 1.9/1.10).
find_package(Boost REQUIRED COMPONENTS program_options)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_executable(raymcl-bench main.cpp bench.cpp naive_prototype.cpp report.cpp chart.cpp)
target_include_directories(raymcl-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${OpenCV_INCLUDE_DIRS})
target_link_libraries(raymcl-bench PRIVATE raymcl::core raymcl::mesh_io raymcl::simulation raymcl::service raymcl::tools_common raymcl::chart Boost::program_options
  opencv_core opencv_imgproc opencv_imgcodecs)
# The default --map is the bundled office map of this source tree.
target_compile_definitions(raymcl-bench PRIVATE RAYMCL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
