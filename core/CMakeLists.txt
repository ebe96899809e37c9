# core/ holds three libraries:
#   raymcl::core        the I/O-free engine (core/include, core/src): map, camera model, ray
#                       caster, likelihood, motion model, particle filter and its policies.
#                       Embree, TBB and Eigen only.
#   raymcl::mesh_io     reading meshes with assimp (behind a whole-file PLY check), writing PLY.
#   raymcl::simulation  synthetic worlds and sensors for the simulator, map tools and tests:
#                       depth rendering, Kinect noise, surface texture, extrusion (mesh_builder).
file(GLOB RAYMCL_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(raymcl_core STATIC ${RAYMCL_CORE_SOURCES})
add_library(raymcl::core ALIAS raymcl_core)
target_include_directories(raymcl_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(raymcl_core PUBLIC embree TBB::tbb Eigen3::Eigen)
# AVX-512/AVX2 come from Embree's own ISA dispatch; our code stays portable x86-64.

file(GLOB RAYMCL_MESH_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mesh_io/src/*.cpp)
add_library(raymcl_mesh_io STATIC ${RAYMCL_MESH_IO_SOURCES})
add_library(raymcl::mesh_io ALIAS raymcl_mesh_io)
target_include_directories(raymcl_mesh_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/mesh_io/include)
target_link_libraries(raymcl_mesh_io PUBLIC raymcl::core PRIVATE assimp::assimp)

file(GLOB RAYMCL_SIMULATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/simulation/src/*.cpp)
add_library(raymcl_simulation STATIC ${RAYMCL_SIMULATION_SOURCES})
add_library(raymcl::simulation ALIAS raymcl_simulation)
target_include_directories(raymcl_simulation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/simulation/include)
target_link_libraries(raymcl_simulation PUBLIC raymcl::core)
