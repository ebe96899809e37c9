#include "raymcl/ordered_pipeline.hpp"

#include <tbb/parallel_pipeline.h>

namespace raymcl {

void ordered_pipeline(std::size_t n, std::size_t in_flight,
                      const std::function<void(std::size_t, std::size_t)>& work,
                      const std::function<void(std::size_t, std::size_t)>& finish) {
  if (n == 0) return;
  if (in_flight == 0) in_flight = 1;
  std::size_t next = 0;  // touched by the serial source only
  tbb::parallel_pipeline(
      in_flight,
      tbb::make_filter<void, std::size_t>(tbb::filter_mode::serial_in_order,
                                          [&](tbb::flow_control& control) -> std::size_t {
                                            if (next == n) {
                                              control.stop();
                                              return 0;
                                            }
                                            return next++;
                                          }) &
          tbb::make_filter<std::size_t, std::size_t>(tbb::filter_mode::parallel,
                                                     [&](std::size_t k) {
                                                       work(k, k % in_flight);
                                                       return k;
                                                     }) &
          tbb::make_filter<std::size_t, void>(tbb::filter_mode::serial_in_order,
                                              [&](std::size_t k) { finish(k, k % in_flight); }));
}

}  // namespace raymcl
