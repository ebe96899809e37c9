# raymcl-map: mesh info, conversion, occupancy-grid extrusion, TSDF fusion of RGB-D recordings,
# simplification and pose-file transforms (README.md "Programs"; tools/map/README.md).
find_package(yaml-cpp REQUIRED)
find_package(Boost REQUIRED COMPONENTS program_options)
find_package(OpenMP REQUIRED COMPONENTS CXX)
include(raymcl_find_open3d)

# raymcl_map_building: fusion, simplification, floor alignment and surface comparison — the only
# code of the project that links Open3D (privately: its headers stay in these .cpp files).
add_library(raymcl_map_building STATIC
  open3d_mesh.cpp
  tsdf_fusion.cpp
  mesh_pieces.cpp
  quadric_simplifier.cpp
  floor_alignment.cpp
  surface_distance.cpp
  view_comparison.cpp)
add_library(raymcl::map_building ALIAS raymcl_map_building)
target_include_directories(raymcl_map_building PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(raymcl_map_building PUBLIC raymcl::core raymcl::recording raymcl::tools_common
                      PRIVATE raymcl::simulation raymcl::open3d OpenMP::OpenMP_CXX)

add_executable(raymcl-map
  main.cpp
  map_command_line.cpp
  fuse_command.cpp
  simplify_command.cpp
  transform_poses_command.cpp
  occupancy_map_io.cpp
  box_list_io.cpp
  yaml_fields.cpp)
target_include_directories(raymcl-map PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(raymcl-map PRIVATE raymcl::core raymcl::mesh_io raymcl::simulation
                      raymcl::map_building raymcl::recording raymcl::tools_common yaml-cpp
                      Boost::program_options)
