# raymcl_core: the I/O-free engine (map, camera, ray caster, likelihood, filter).
file(GLOB RAYMCL_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(raymcl_core STATIC ${RAYMCL_CORE_SOURCES})
add_library(raymcl::core ALIAS raymcl_core)
target_include_directories(raymcl_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(raymcl_core PUBLIC embree TBB::tbb Eigen3::Eigen PRIVATE assimp::assimp)
# AVX-512/AVX2 come from Embree's own ISA dispatch; our code stays portable x86-64.
