# The mesh cut at camera height (a floor plan of walls and furniture), shared by raymcl-view and
# raymcl-web so that both draw the same map.
add_library(raymcl_map_slice STATIC map_slice.cpp)
add_library(raymcl::map_slice ALIAS raymcl_map_slice)
target_include_directories(raymcl_map_slice PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(raymcl_map_slice PUBLIC raymcl::core)
