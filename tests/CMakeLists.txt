# One GoogleTest executable per test file; tests/ mirrors the source tree.
find_package(GTest REQUIRED)
include(GoogleTest)

set(RAYMCL_TEST_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data")
get_filename_component(RAYMCL_TEST_DATA_DIR "${RAYMCL_TEST_DATA_DIR}" ABSOLUTE)

# raymcl_add_test_dir(<dir> <libs...>): every <dir>/test_*.cpp becomes test_<name>.
function(raymcl_add_test_dir dir)
  file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/test_*.cpp)
  foreach(src ${test_sources})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE ${ARGN} raymcl_test_support GTest::gtest GTest::gtest_main GTest::gmock)
    target_compile_definitions(${name} PRIVATE
      RAYMCL_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
      RAYMCL_BINARY_DIR="${CMAKE_BINARY_DIR}"
      RAYMCL_SHARED_DATA_DIR="${RAYMCL_TEST_DATA_DIR}")
    gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
      WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
      # A GTEST_SKIP is reported by ctest as skipped (and listed at the end), not as passed.
      PROPERTIES TIMEOUT 600 SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
  endforeach()
endfunction()

# Shared helpers for tests (synthetic scenes etc.).
file(GLOB RAYMCL_TEST_SUPPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_library(raymcl_test_support STATIC ${RAYMCL_TEST_SUPPORT_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/support/test_support.hpp)
target_include_directories(raymcl_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(raymcl_test_support PUBLIC raymcl::core raymcl::mesh_io raymcl::simulation GTest::gtest)
target_compile_definitions(raymcl_test_support PRIVATE
  RAYMCL_SHARED_DATA_DIR="${RAYMCL_TEST_DATA_DIR}"
  RAYMCL_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  RAYMCL_BINARY_DIR="${CMAKE_BINARY_DIR}")
set_target_properties(raymcl_test_support PROPERTIES LINKER_LANGUAGE CXX)

raymcl_add_test_dir(core raymcl::core raymcl::mesh_io)
raymcl_add_test_dir(core/mesh_io raymcl::mesh_io)
raymcl_add_test_dir(core/simulation raymcl::simulation raymcl::mesh_io)
if(TARGET raymcl::service)
  raymcl_add_test_dir(service raymcl::service)
endif()
if(RAYMCL_BUILD_TOOLS)
  raymcl_add_test_dir(tools raymcl::core raymcl::mesh_io raymcl::simulation)
  # Unit tests of raymcl-sim's parts (tools/sim is the raymcl_sim_tool library).
  if(TARGET raymcl::sim_tool)
    raymcl_add_test_dir(tools/sim raymcl::sim_tool raymcl::mesh_io)
  endif()
  if(TARGET raymcl::chart)
    raymcl_add_test_dir(tools/chart raymcl::chart)
  endif()
  if(TARGET raymcl::scenarios_tool)
    raymcl_add_test_dir(tools/scenarios raymcl::scenarios_tool)
    add_dependencies(test_recording_cache raymcl-sim)
  endif()
endif()

# Generated Python LCM bindings (docs/lcm_interface.md): byte-compile, import without the lcm package, and
# compare raymcl.* encodings byte for byte with the C++ bindings. Exit 77 = skipped.
if(TARGET raymcl::service)
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    add_executable(lcm_encode_sample service/lcm_encode_sample.cpp)
    target_link_libraries(lcm_encode_sample PRIVATE raymcl::lcmtypes)
    add_test(NAME lcmtypes_python
      COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/service/test_python_types.py
              --python-dir ${RAYMCL_LCMTYPES_PYTHON_DIR}
              --cpp-encoder $<TARGET_FILE:lcm_encode_sample>)
    set_tests_properties(lcmtypes_python PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 60)
  endif()
endif()

# The daemon's inbox, filter worker and state saver, in process (service/daemon/).
foreach(daemon_test test_inbox test_filter_worker test_state_saver)
  if(TARGET ${daemon_test})
    target_link_libraries(${daemon_test} PRIVATE raymcl::daemon)
  endif()
endforeach()

# tests/tools/test_map_tool runs the built raymcl-map binary.
if(TARGET test_map_tool AND TARGET raymcl-map)
  add_dependencies(test_map_tool raymcl-map)
endif()

# tests/tools/test_bench runs the built raymcl-bench.
if(TARGET test_bench AND TARGET raymcl-bench)
  add_dependencies(test_bench raymcl-bench)
endif()

# Pipeline tests run the programs.
find_package(ZLIB REQUIRED)
if(TARGET test_replay)
  add_dependencies(test_replay raymcl-replay raymcl-sim)
  target_link_libraries(test_replay PRIVATE ZLIB::ZLIB)
endif()
if(TARGET test_rig_replay)
  add_dependencies(test_rig_replay raymcl-replay raymcl-sim raymcl-daemon)
  target_link_libraries(test_rig_replay PRIVATE ZLIB::ZLIB)
endif()
# tests/service/test_wheel_odometry_pipeline runs raymcl-sim (wheel odometry), -replay and -daemon.
if(TARGET test_wheel_odometry_pipeline)
  add_dependencies(test_wheel_odometry_pipeline raymcl-replay raymcl-sim raymcl-daemon)
  target_link_libraries(test_wheel_odometry_pipeline PRIVATE ZLIB::ZLIB)
endif()
if(TARGET test_daemon)
  add_dependencies(test_daemon raymcl-daemon raymcl-sim)
  target_link_libraries(test_daemon PRIVATE ZLIB::ZLIB)
endif()
if(TARGET raymcl-replay AND TARGET raymcl-sim)
  add_test(NAME python_decodes_estimates
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/service/python_estimate_test.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
  set_tests_properties(python_decodes_estimates PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 400)
endif()

# tests/tools/test_sim runs the built raymcl-sim and reads what it writes (LCM log with the
# project's types and depth decoder, TUM folder PNGs).
if(TARGET test_sim AND TARGET raymcl-sim)
  add_dependencies(test_sim raymcl-sim)
  find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
  target_link_libraries(test_sim PRIVATE raymcl::service opencv_core opencv_imgcodecs)
endif()

# tests/tools/test_scenarios runs the built raymcl-scenarios (which runs raymcl-sim and -replay).
if(TARGET test_scenarios AND TARGET raymcl-scenarios)
  add_dependencies(test_scenarios raymcl-scenarios)
endif()

# tests/tools/test_eval_view runs the built raymcl-eval, raymcl-view and raymcl-replay on a log
# made by raymcl-sim (or, without it, by the test itself); it reads the PNGs back with OpenCV.
if(TARGET test_eval_view)
  find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
  target_include_directories(test_eval_view PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(test_eval_view PRIVATE raymcl::service ${OpenCV_LIBS})
  add_dependencies(test_eval_view raymcl-eval raymcl-view raymcl-replay)
  if(TARGET raymcl-sim)
    add_dependencies(test_eval_view raymcl-sim)
  endif()
endif()

# Fuzz targets' corpus replays (and, with RAYMCL_FUZZ, the libFuzzer binaries): tests/fuzz/.
add_subdirectory(fuzz)
if(TARGET test_faults)
  add_dependencies(test_faults raymcl-replay raymcl-sim raymcl-daemon)
endif()

# tests/tools/test_openni2 runs the built raymcl-openni2 on OpenNI2's Dummy device (skips where
# the tool or the driver is absent); test_openni2_parts unit-tests its device-independent parts.
if(TARGET test_openni2)
  if(TARGET raymcl-openni2)
    add_dependencies(test_openni2 raymcl-openni2)
  endif()
  find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
  target_include_directories(test_openni2 PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/service)
  target_include_directories(test_openni2 SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(test_openni2 PRIVATE raymcl::service opencv_core opencv_imgcodecs)
endif()
if(TARGET test_openni2_parts)
  target_sources(test_openni2_parts PRIVATE
    ${CMAKE_SOURCE_DIR}/tools/openni2/frame_pairer.cpp
    ${CMAKE_SOURCE_DIR}/tools/openni2/rate_throttle.cpp
    ${CMAKE_SOURCE_DIR}/tools/openni2/timestamp_mapper.cpp)
  target_include_directories(test_openni2_parts PRIVATE ${CMAKE_SOURCE_DIR}/tools/openni2)
endif()

# tests/tools/test_vo runs the built raymcl-vo (and raymcl-sim, raymcl-replay) on simulated logs.
if(TARGET test_vo AND TARGET raymcl-vo)
  add_dependencies(test_vo raymcl-vo raymcl-sim raymcl-replay)
  target_include_directories(test_vo PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/service)
  target_link_libraries(test_vo PRIVATE raymcl::service)
endif()

# tests/tools/test_map_fusion runs raymcl-map fuse/simplify/transform-poses on recordings
# raymcl-sim makes; it measures surfaces with the map tool's own surface distance (unit-tested
# in test_surface_distance) and reads transforms with the recording library.
foreach(test test_map_fusion test_surface_distance)
  if(TARGET ${test} AND TARGET raymcl::map_building)
    target_link_libraries(${test} PRIVATE raymcl::map_building raymcl::recording raymcl::mesh_io)
  endif()
endforeach()
if(TARGET test_map_fusion AND TARGET raymcl-map AND TARGET raymcl-sim)
  add_dependencies(test_map_fusion raymcl-map raymcl-sim)
endif()

# tests/tools/test_import runs raymcl-import (and raymcl-sim) and decodes the logs.
if(TARGET test_import AND TARGET raymcl-import)
  add_dependencies(test_import raymcl-import raymcl-sim)
  find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
  target_include_directories(test_import SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(test_import PRIVATE raymcl::service opencv_core opencv_imgcodecs)
endif()

# tests/tools/test_web_* run the built raymcl-web: its parts (test_web_parts), hostile input and
# the protocol over real sockets (test_web_server), and a real headless Chromium driven over the
# DevTools protocol (test_web_browser; tests/tools/web/ holds the helpers). All in a private
# network namespace, so that LCM multicast and the ports stay inside the test.
if(TARGET test_web_parts AND TARGET raymcl::web)
  target_link_libraries(test_web_parts PRIVATE raymcl::web)
endif()
if(TARGET test_json_reader)
  target_link_libraries(test_json_reader PRIVATE raymcl::tools_common)
endif()
foreach(web_test test_web_server test_web_browser)
  if(TARGET ${web_test} AND TARGET raymcl-web)
    find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
    target_sources(${web_test} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tools/web/web_test_support.cpp
                                       ${CMAKE_CURRENT_SOURCE_DIR}/tools/web/devtools.cpp)
    target_include_directories(${web_test} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tools/web)
    target_include_directories(${web_test} SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
    target_link_libraries(${web_test} PRIVATE raymcl::web opencv_core opencv_imgcodecs)
    add_dependencies(${web_test} raymcl-web raymcl-sim raymcl-replay raymcl-daemon)
  endif()
endforeach()
