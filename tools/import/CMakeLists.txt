# raymcl-import: an RGB-D recording folder (7-Scenes or TUM RGB-D) → an LCM log with depth frames,
# ground truth and optional synthetic VO (tools/import/README.md).
add_executable(raymcl-import main.cpp import_options.cpp)
target_include_directories(raymcl-import PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(raymcl-import PRIVATE raymcl::recording raymcl::sim_tool raymcl::service
                      raymcl::mesh_io raymcl::simulation
                      raymcl::tools_common)
