add_executable(raymcl-replay main.cpp)
target_link_libraries(raymcl-replay PRIVATE raymcl::service raymcl::tools_common)
