# Small helpers shared by the programs in tools/ (terminal progress, argument errors).
add_library(raymcl_tools_common STATIC progress_bar.cpp)
add_library(raymcl::tools_common ALIAS raymcl_tools_common)
target_include_directories(raymcl_tools_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
