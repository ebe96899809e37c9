# Fuzz targets (tests/fuzz/README.md). Every target fuzz_<name>.cpp is built
#  - as a libFuzzer binary fuzz_<name> when RAYMCL_FUZZ is ON (clang only; `make fuzz`), and
#  - always, with replay_main.cpp, as fuzz_replay_<name>: ctest test fuzz_corpus_<name> replays
#    the committed seed corpus corpus/<name>/ and every crash input kept in regression/<name>/.
# fuzz_make_corpus regenerates the seed corpora (valid encoded messages, meshes, configs).
if(RAYMCL_FUZZ)
  # The core's ray casting and scoring loops spend most of a bus_pipeline execution in
  # comparison tracing, which only helps to fuzz parsers: edge coverage is kept there.
  target_compile_options(raymcl_core PRIVATE -fno-sanitize-coverage=trace-cmp)
endif()

set(RAYMCL_FUZZ_SERVICE_TARGETS kinect_frame openni_images fovis_update init bus_pipeline config
    state_file)
set(RAYMCL_FUZZ_CORE_TARGETS mesh)

foreach(name IN LISTS RAYMCL_FUZZ_SERVICE_TARGETS RAYMCL_FUZZ_CORE_TARGETS)
  if(name IN_LIST RAYMCL_FUZZ_CORE_TARGETS)
    set(libs raymcl::core raymcl::mesh_io)
  else()
    set(libs raymcl::service)
  endif()
  set(variants fuzz_replay_${name})
  if(RAYMCL_FUZZ)
    list(APPEND variants fuzz_${name})
  endif()
  foreach(exe IN LISTS variants)
    if(exe STREQUAL "fuzz_${name}")
      add_executable(${exe} fuzz_${name}.cpp)
      target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
    else()
      add_executable(${exe} fuzz_${name}.cpp replay_main.cpp)
    endif()
    target_link_libraries(${exe} PRIVATE ${libs})
    target_compile_definitions(${exe} PRIVATE RAYMCL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  endforeach()
  set(inputs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/regression/${name})
    list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/regression/${name})
  endif()
  if(name STREQUAL "config")
    # The bundled maps' configs are seeds as they are (no copies to go stale when keys are
    # added): every documented key is in them.
    file(GLOB _map_configs ${CMAKE_SOURCE_DIR}/maps/*/raymcl.yaml)
    list(APPEND inputs ${_map_configs})
  endif()
  add_test(NAME fuzz_corpus_${name} COMMAND fuzz_replay_${name} ${inputs})
  set_tests_properties(fuzz_corpus_${name} PROPERTIES TIMEOUT 300)
endforeach()

# raymcl-web's client messages: the parser's two sources are compiled in directly, so that the
# target builds without the tools (`make fuzz` configures RAYMCL_BUILD_TOOLS=OFF).
set(_client_sources ${CMAKE_SOURCE_DIR}/tools/web/client_command.cpp
                    ${CMAKE_SOURCE_DIR}/tools/common/json_reader.cpp)
set(_client_variants fuzz_replay_client_command)
if(RAYMCL_FUZZ)
  list(APPEND _client_variants fuzz_client_command)
endif()
foreach(exe IN LISTS _client_variants)
  if(exe STREQUAL "fuzz_client_command")
    add_executable(${exe} fuzz_client_command.cpp ${_client_sources})
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${exe} fuzz_client_command.cpp replay_main.cpp ${_client_sources})
  endif()
  target_include_directories(${exe} PRIVATE ${CMAKE_SOURCE_DIR}/tools/web ${CMAKE_SOURCE_DIR}/tools/common)
  target_link_libraries(${exe} PRIVATE raymcl::service)
endforeach()
add_test(NAME fuzz_corpus_client_command
         COMMAND fuzz_replay_client_command ${CMAKE_CURRENT_SOURCE_DIR}/corpus/client_command)
set_tests_properties(fuzz_corpus_client_command PROPERTIES TIMEOUT 300)

add_executable(fuzz_make_corpus make_corpus.cpp)
target_link_libraries(fuzz_make_corpus PRIVATE raymcl::service)
find_package(ZLIB REQUIRED)
target_link_libraries(fuzz_make_corpus PRIVATE ZLIB::ZLIB)
