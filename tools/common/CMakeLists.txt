# Small helpers shared by the programs in tools/ (command line and errors, terminal progress,
# JSON reading and writing, printf-style text; png_file.hpp is header-only so that only drawing
# tools need OpenCV).
add_library(raymcl_tools_common STATIC command_line.cpp json_reader.cpp json_text.cpp progress_bar.cpp
            atomic_output_file.cpp)
add_library(raymcl::tools_common ALIAS raymcl_tools_common)
target_include_directories(raymcl_tools_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
