# Each tools/<name>/ with a CMakeLists.txt is one program (raymcl-<name>), or a helper library.
set(RAYMCL_SKIP_TOOLS "" CACHE STRING "Tool directories not to build (semicolon list), for partial builds")
file(GLOB tool_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${tool_dirs})
  get_filename_component(name ${dir} NAME)
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt AND NOT name IN_LIST RAYMCL_SKIP_TOOLS)
    add_subdirectory(${dir})
  endif()
endforeach()
