# raymcl_service: the LCM layer around the I/O-free core (docs/lcm_interface.md): depth decoding,
# wire guards against hostile messages, VO accumulation, the Localizer and its bookkeeping.
find_package(ZLIB REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Boost REQUIRED COMPONENTS program_options)

file(GLOB RAYMCL_SERVICE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(raymcl_service STATIC ${RAYMCL_SERVICE_SOURCES})
add_library(raymcl::service ALIAS raymcl_service)
target_include_directories(raymcl_service PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(raymcl_service PUBLIC raymcl::core raymcl::mesh_io raymcl::lcmtypes lcm::lcm ZLIB::ZLIB Boost::program_options PRIVATE yaml-cpp)

# raymcl_daemon: the daemon's inbox, filter worker and LCM wiring (tests use the first two
# without LCM threads); raymcl-daemon is its main.
add_library(raymcl_daemon STATIC daemon/inbox.cpp daemon/filter_worker.cpp daemon/state_saver.cpp
            daemon/daemon.cpp)
add_library(raymcl::daemon ALIAS raymcl_daemon)
target_include_directories(raymcl_daemon PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/daemon)
target_link_libraries(raymcl_daemon PUBLIC raymcl::service Threads::Threads)
add_executable(raymcl-daemon daemon/main.cpp)
target_link_libraries(raymcl-daemon PRIVATE raymcl::daemon)
