cmake_minimum_required(VERSION 3.20)
project(raymcl VERSION 0.1.0 LANGUAGES C CXX)

option(RAYMCL_BUILD_TESTS "Build the GoogleTest suite" ON)
option(RAYMCL_BUILD_TOOLS "Build the programs in tools/" ON)
option(RAYMCL_WERROR "Treat warnings as errors" OFF)
option(RAYMCL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RAYMCL_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only; see `make fuzz`)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

add_compile_options(-Wall -Wextra)
if(RAYMCL_WERROR)
  add_compile_options(-Werror)
endif()
if(RAYMCL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(RAYMCL_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "RAYMCL_FUZZ needs clang (-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++)")
  endif()
  # Coverage feedback for libFuzzer in every library, plus ASan and UBSan; the fuzz binaries
  # themselves link -fsanitize=fuzzer (tests/fuzz/CMakeLists.txt). "undefined" alone is the
  # throughput build for targets whose cost is a third-party allocator pattern (mesh: assimp
  # fills a fresh 16 MiB buffer per file, which ASan's allocator maps anew every time).
  set(RAYMCL_FUZZ_SANITIZERS "address,undefined" CACHE STRING
      "sanitizers of the fuzz build (address,undefined or undefined)")
  add_compile_options(-fsanitize=fuzzer-no-link,${RAYMCL_FUZZ_SANITIZERS} -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined -g)
  add_link_options(-fsanitize=${RAYMCL_FUZZ_SANITIZERS})
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(assimp REQUIRED)
find_package(Threads REQUIRED)

add_subdirectory(core)
add_subdirectory(lcmtypes)
add_subdirectory(service)
if(RAYMCL_BUILD_TOOLS)
  # Here, not in tools/map: imported targets are seen only below the directory that finds them,
  # and the tests link the map tool's library too.
  include(raymcl_find_open3d)
  add_subdirectory(tools)
endif()
if(RAYMCL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
elseif(RAYMCL_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)  # Without the GoogleTest suite (tests/ adds it otherwise).
endif()
