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
      WORKING_DIRECTORY ${CMAKE_BINARY_DIR} PROPERTIES TIMEOUT 600)
  endforeach()
endfunction()

# Shared helpers for tests (synthetic scenes etc.).
file(GLOB RAYMCL_TEST_SUPPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_library(raymcl_test_support STATIC ${RAYMCL_TEST_SUPPORT_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/support/test_support.hpp)
target_include_directories(raymcl_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(raymcl_test_support PUBLIC raymcl::core GTest::gtest)
set_target_properties(raymcl_test_support PROPERTIES LINKER_LANGUAGE CXX)

raymcl_add_test_dir(core raymcl::core)
if(TARGET raymcl::service)
  raymcl_add_test_dir(service raymcl::service)
endif()
if(RAYMCL_BUILD_TOOLS)
  raymcl_add_test_dir(tools raymcl::core)
endif()
