// occupy_unknown_near_occupied against the definition checked voxel by voxel: an unknown voxel
// becomes occupied iff its centre is within the radius of the centre of a voxel occupied before.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "tabv/mapping/occupancy_grid.hpp"

namespace tabv::mapping {
namespace {

TEST(OccupancyGrid, UnknownNearOccupiedBecomesOccupiedAndNothingElseChanges) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> state(0, 99);
  for (double radius : {0.1, 0.25, 0.3, 0.45}) {
    OccupancyGrid g(Eigen::Vector3d(-1.0, 2.0, 0.0), Eigen::Vector3i(14, 11, 9), 0.1);
    for (auto& c : g.cells()) {
      const int r = state(rng);
      c = r < 4 ? CellState::kOccupied : (r < 50 ? CellState::kFree : CellState::kUnknown);
    }
    const OccupancyGrid before = g;
    const std::size_t changed = occupy_unknown_near_occupied(radius, &g);
    std::size_t expected_changes = 0;
    const Eigen::Vector3i n = g.size();
    for (int k = 0; k < n.z(); ++k) {
      for (int j = 0; j < n.y(); ++j) {
        for (int i = 0; i < n.x(); ++i) {
          CellState want = before.at(i, j, k);
          if (want == CellState::kUnknown) {
            for (int kk = 0; kk < n.z() && want == CellState::kUnknown; ++kk) {
              for (int jj = 0; jj < n.y() && want == CellState::kUnknown; ++jj) {
                for (int ii = 0; ii < n.x(); ++ii) {
                  if (before.at(ii, jj, kk) == CellState::kOccupied &&
                      (g.center_W(i, j, k) - g.center_W(ii, jj, kk)).norm() <= radius + 1e-9) {
                    want = CellState::kOccupied;
                    ++expected_changes;
                    break;
                  }
                }
              }
            }
          }
          ASSERT_EQ(g.at(i, j, k), want) << "radius " << radius << " voxel " << i << " " << j << " " << k;
        }
      }
    }
    EXPECT_EQ(changed, expected_changes);
    EXPECT_GT(changed, 0u);
  }
}

TEST(OccupancyGrid, ZeroRadiusChangesNothing) {
  OccupancyGrid g(Eigen::Vector3d::Zero(), Eigen::Vector3i(4, 4, 4), 0.1);
  g.set(1, 1, 1, CellState::kOccupied);
  EXPECT_EQ(occupy_unknown_near_occupied(0.0, &g), 0u);
  EXPECT_EQ(g.count(CellState::kOccupied), 1u);
  // A radius below one voxel reaches no neighbour either.
  EXPECT_EQ(occupy_unknown_near_occupied(0.09, &g), 0u);
  // One voxel: the 6 face neighbours.
  EXPECT_EQ(occupy_unknown_near_occupied(0.1, &g), 6u);
}

}  // namespace
}  // namespace tabv::mapping
