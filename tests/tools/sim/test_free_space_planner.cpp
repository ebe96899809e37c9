// FreeSpacePlanner: walks from cell to cell of one component as clear straight segments, none
// between components.
#include <gtest/gtest.h>

#include "sim_test_maps.hpp"
#include "walk_space.hpp"

using namespace raymcl;
using namespace raymcl::sim;

TEST(FreeSpacePlanner, PlansClearWalksAcrossTheOffice) {
  const WalkSpace space(test::office_map(), PathOptions{}, PlatformOptions{});
  const FreeSpacePlanner& planner = space.planner();
  const std::vector<int>& cells = space.reachable_cells();
  ASSERT_GT(cells.size(), 5000u);  // most of the 830 m² at 0.25 m cells
  int planned = 0;
  for (std::size_t i = 0; i < 12; ++i) {
    const int from = cells[(i * 7919) % cells.size()], to = cells[(i * 104729 + 17) % cells.size()];
    const auto route = planner.plan(from, to);
    ASSERT_GE(route.size(), 2u) << i;
    EXPECT_TRUE(route.front().isApprox(planner.centre(from)));
    EXPECT_TRUE(route.back().isApprox(planner.centre(to)));
    double length = 0.0;
    for (std::size_t k = 1; k < route.size(); ++k) {
      EXPECT_TRUE(space.clearance().clear(route[k - 1], route[k])) << i << " segment " << k;
      length += (route[k] - route[k - 1]).norm();
    }
    EXPECT_GE(length, (route.back() - route.front()).norm() - 1e-9);
    ++planned;
  }
  EXPECT_EQ(planned, 12);
  // Cells outside the largest component cannot be reached from it.
  for (std::size_t c = 0; c < planner.cells().size(); ++c)
    if (planner.component(static_cast<int>(c)) != planner.component(cells.front())) {
      EXPECT_TRUE(planner.plan(cells.front(), static_cast<int>(c)).empty());
      break;
    }
}
