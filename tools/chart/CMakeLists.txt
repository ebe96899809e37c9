# raymcl::chart: the figures of raymcl-eval (x-y line charts) and raymcl-bench (stacked bars),
# drawn with OpenCV from one set of primitives (ticks, text, dashed lines). A library, not a
# program: it has no main.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_library(raymcl_chart STATIC chart_primitives.cpp line_chart.cpp bar_chart.cpp)
add_library(raymcl::chart ALIAS raymcl_chart)
target_include_directories(raymcl_chart PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(raymcl_chart SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(raymcl_chart PUBLIC opencv_core opencv_imgproc opencv_imgcodecs)
