# LCM message types (docs/lcm_interface.md): the ecosystem's wire-compatible copies (kinect, bot_core, fovis)
# and raymcl's own. C++ and Python bindings are generated at build time by lcm-gen into
# ${CMAKE_BINARY_DIR}/lcmtypes/{cpp,python}; nothing generated is kept in the source tree.
#
# Exposes:
#   raymcl_lcmtypes (alias raymcl::lcmtypes)  INTERFACE: generated C++ include dir (SYSTEM) + LCM
#   lcm::lcm                                  the LCM library (imported, GLOBAL)
#   RAYMCL_LCMTYPES_PYTHON_DIR (cache)        the generated Python packages' parent directory
#   raymcl_lcmtypes_gen                       the generation step (custom target)

# --- Find LCM ------------------------------------------------------------------------------
# A newer LCM (>= 1.4) installs a CMake config with lcm::lcm and lcm::lcm-gen; Debian 12's 1.3.1
# ships only lcm.pc, which requires glib headers that the C++ API does not need, so fall back to
# a plain library/header search (docs/lcm_interface.md "LCM facts").
find_package(lcm CONFIG QUIET)
if(TARGET lcm::lcm)
  get_target_property(_raymcl_lcm_imported lcm::lcm IMPORTED)
  get_target_property(_raymcl_lcm_global lcm::lcm IMPORTED_GLOBAL)
  if(_raymcl_lcm_imported AND NOT _raymcl_lcm_global)
    # The config's imported targets are local to this directory; service/ and tools/ need them.
    set_target_properties(lcm::lcm PROPERTIES IMPORTED_GLOBAL TRUE)
  endif()
  message(STATUS "LCM: CMake config ${lcm_DIR}")
else()
  find_library(LCM_LIBRARY NAMES lcm)
  find_path(LCM_INCLUDE_DIR NAMES lcm/lcm-cpp.hpp)
  if(NOT LCM_LIBRARY OR NOT LCM_INCLUDE_DIR)
    message(FATAL_ERROR
      "LCM not found (install liblcm-dev, or set LCM_LIBRARY and LCM_INCLUDE_DIR)")
  endif()
  add_library(lcm::lcm UNKNOWN IMPORTED GLOBAL)
  set_target_properties(lcm::lcm PROPERTIES
    IMPORTED_LOCATION "${LCM_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${LCM_INCLUDE_DIR}")
  message(STATUS "LCM: ${LCM_LIBRARY} (headers in ${LCM_INCLUDE_DIR})")
endif()

if(TARGET lcm::lcm-gen)
  set(RAYMCL_LCM_GEN $<TARGET_FILE:lcm::lcm-gen>)
else()
  find_program(LCM_GEN_EXECUTABLE NAMES lcm-gen)
  if(NOT LCM_GEN_EXECUTABLE)
    message(FATAL_ERROR "lcm-gen not found (install liblcm-bin, or set LCM_GEN_EXECUTABLE)")
  endif()
  set(RAYMCL_LCM_GEN ${LCM_GEN_EXECUTABLE})
endif()

# --- Generate -----------------------------------------------------------------------------
# Every .lcm file is named <package>_<type>.lcm; the output list is derived from that.
file(GLOB RAYMCL_LCM_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.lcm)
list(SORT RAYMCL_LCM_FILES)
set(_gen_root ${CMAKE_BINARY_DIR}/lcmtypes)
set(_cpp_dir ${_gen_root}/cpp)
set(_py_dir ${_gen_root}/python)

set(_outputs)
set(_packages)
foreach(lcm_file ${RAYMCL_LCM_FILES})
  get_filename_component(stem ${lcm_file} NAME_WE)
  # Packages used here: kinect, bot_core, fovis, raymcl. bot_core itself contains '_'.
  string(REGEX MATCH "^(bot_core|kinect|fovis|raymcl)_(.+)$" _m ${stem})
  if(NOT _m)
    message(FATAL_ERROR "${lcm_file}: name must be <package>_<type>.lcm with a known package")
  endif()
  set(pkg ${CMAKE_MATCH_1})
  set(type ${CMAKE_MATCH_2})
  list(APPEND _packages ${pkg})
  list(APPEND _outputs ${_cpp_dir}/${pkg}/${type}.hpp ${_py_dir}/${pkg}/${type}.py)
endforeach()
list(REMOVE_DUPLICATES _packages)
foreach(pkg ${_packages})
  list(APPEND _outputs ${_py_dir}/${pkg}/__init__.py)
endforeach()

# One lcm-gen call for all files: Python's per-package __init__.py is shared between types.
# The output dirs are wiped first so that a removed or renamed type leaves nothing stale.
# --cpp-std c++11 makes constants `static constexpr` (implicitly inline in C++17), so ODR-using
# one (e.g. binding it to a const& in EXPECT_EQ or std::max) links at -O0 too.
add_custom_command(
  OUTPUT ${_outputs}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${_cpp_dir} ${_py_dir}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_cpp_dir} ${_py_dir}
  COMMAND ${RAYMCL_LCM_GEN} --cpp --cpp-std c++11 --cpp-hpath ${_cpp_dir}
          --python --ppath ${_py_dir}
          ${RAYMCL_LCM_FILES}
  DEPENDS ${RAYMCL_LCM_FILES}
  COMMENT "lcm-gen: C++ and Python bindings for ${CMAKE_CURRENT_SOURCE_DIR}/*.lcm"
  VERBATIM)
add_custom_target(raymcl_lcmtypes_gen DEPENDS ${_outputs})

add_library(raymcl_lcmtypes INTERFACE)
add_library(raymcl::lcmtypes ALIAS raymcl_lcmtypes)
add_dependencies(raymcl_lcmtypes raymcl_lcmtypes_gen)
# SYSTEM: the generated code is not ours to keep -Wall -Wextra clean.
target_include_directories(raymcl_lcmtypes SYSTEM INTERFACE ${_cpp_dir})
target_link_libraries(raymcl_lcmtypes INTERFACE lcm::lcm)

set(RAYMCL_LCMTYPES_PYTHON_DIR ${_py_dir} CACHE INTERNAL "Generated Python LCM packages")
set(RAYMCL_LCMTYPES_CPP_DIR ${_cpp_dir} CACHE INTERNAL "Generated C++ LCM headers")
