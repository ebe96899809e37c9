# raymcl-eval: Monte Carlo evaluation over particle counts and seeds (README.md "Programs"; Fallon et al. §1.4).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_executable(raymcl-eval
  main.cpp
  eval_options.cpp
  eval_run.cpp
  run_pool.cpp
  eval_report.cpp
  eval_plots.cpp)
target_include_directories(raymcl-eval PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${OpenCV_INCLUDE_DIRS})
target_link_libraries(raymcl-eval PRIVATE raymcl::service raymcl::tools_common raymcl::chart lcm::lcm ${OpenCV_LIBS})
