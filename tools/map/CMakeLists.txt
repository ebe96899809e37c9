# raymcl-map: mesh info, conversion, and occupancy-grid extrusion (SPEC §5).
find_package(yaml-cpp REQUIRED)
find_package(Boost REQUIRED COMPONENTS program_options)
add_executable(raymcl-map
  main.cpp
  occupancy_map_io.cpp
  box_list_io.cpp
  yaml_fields.cpp)
target_include_directories(raymcl-map PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(raymcl-map PRIVATE raymcl::core raymcl::mesh_io raymcl::simulation raymcl::tools_common yaml-cpp Boost::program_options)
