# raymcl_service: the LCM layer around the I/O-free core (SPEC §4, §5): depth decoding, wire
# guards against hostile messages, VO accumulation, rejection counters.
find_package(ZLIB REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Boost REQUIRED COMPONENTS program_options)

file(GLOB RAYMCL_SERVICE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(raymcl_service STATIC ${RAYMCL_SERVICE_SOURCES})
add_library(raymcl::service ALIAS raymcl_service)
target_include_directories(raymcl_service PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(raymcl_service PUBLIC raymcl::core raymcl::mesh_io raymcl::lcmtypes lcm::lcm ZLIB::ZLIB Boost::program_options PRIVATE yaml-cpp)

# The daemon's main (SPEC §5 raymcl-daemon).
add_executable(raymcl-daemon daemon/main.cpp daemon/daemon.cpp)
target_link_libraries(raymcl-daemon PRIVATE raymcl::service Threads::Threads)
