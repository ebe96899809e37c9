# raymcl-web: the live view of the localizer in a browser (README.md "Programs"; tools/web/README.md).
# HTTP and WebSocket with Boost.Beast (header-only, Debian's libboost-dev); the page's files in
# www/ are compiled into the binary (embed_assets.cmake), so build/bin/raymcl-web needs nothing
# beside it. raymcl_web holds everything but main() so that tests link the parts.
find_package(Boost REQUIRED)
if(NOT EXISTS "${Boost_INCLUDE_DIRS}/boost/beast.hpp")
  message(STATUS "raymcl-web: Boost.Beast not found (install libboost-dev); skipping")
  return()
endif()

file(GLOB RAYMCL_WEB_ASSETS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/www/*)
list(SORT RAYMCL_WEB_ASSETS)
set(_embedded ${CMAKE_CURRENT_BINARY_DIR}/web_assets_data.cpp)
add_custom_command(
  OUTPUT ${_embedded}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${_embedded} "-DINPUTS=${RAYMCL_WEB_ASSETS}"
          -DBASE=${CMAKE_CURRENT_SOURCE_DIR}/www -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  DEPENDS ${RAYMCL_WEB_ASSETS} ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  COMMENT "raymcl-web: embedding tools/web/www"
  VERBATIM)

add_library(raymcl_web STATIC
  bus_listener.cpp
  client_command.cpp
  depth_comparison.cpp
  estimate_sample.cpp
  http_routes.cpp
  http_server.cpp
  init_request.cpp
  log_playback.cpp
  map_scene.cpp
  outbox.cpp
  rate_limiter.cpp
  recorded_run.cpp
  server_stats.cpp
  view_hub.cpp
  view_messages.cpp
  web_assets.cpp
  web_options.cpp
  websocket_session.cpp
  wire_pose.cpp
  ${_embedded})
add_library(raymcl::web ALIAS raymcl_web)
target_include_directories(raymcl_web PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(raymcl_web PUBLIC raymcl::service raymcl::mesh_io raymcl::tools_common raymcl::map_slice
                      raymcl::lcmtypes lcm::lcm Boost::headers Threads::Threads)

add_executable(raymcl-web main.cpp)
target_link_libraries(raymcl-web PRIVATE raymcl::web)
