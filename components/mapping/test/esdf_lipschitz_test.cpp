// The ESDF changes by at most the L1 distance between two points (|d(p) - d(q)| <= |p - q|_1,
// the contract of tabv::planner::DistanceField that the planner's search uses to skip collision
// samples), on random occupancy with both unknown-space policies and with smoothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "tabv/mapping/esdf.hpp"
#include "tabv/mapping/occupancy_grid.hpp"

namespace tabv::mapping {
namespace {

double WorstL1Ratio(const Esdf& esdf, std::uint32_t seed) {
  std::mt19937 rng(seed);
  const Eigen::Vector3d lo = esdf.min_W() - Eigen::Vector3d::Constant(0.3);
  const Eigen::Vector3d hi = esdf.max_W() + Eigen::Vector3d::Constant(0.3);
  std::uniform_real_distribution<double> u01(0.0, 1.0), step(-0.6, 0.6);
  double worst = 0.0;
  for (int n = 0; n < 20000; ++n) {
    const Eigen::Vector3d p = lo + (hi - lo).cwiseProduct(Eigen::Vector3d(u01(rng), u01(rng), u01(rng)));
    const Eigen::Vector3d q = p + Eigen::Vector3d(step(rng), step(rng), step(rng));
    worst = std::max(worst, std::abs(esdf.distance(p) - esdf.distance(q)) / (p - q).lpNorm<1>());
  }
  return worst;
}

TEST(EsdfLipschitzTest, RandomOccupancy) {
  std::mt19937 rng(11);
  OccupancyGrid grid(Eigen::Vector3d(-1, -1, 0), Eigen::Vector3i(40, 30, 12), 0.1, CellState::kFree);
  std::uniform_int_distribution<int> ux(0, 39), uy(0, 29), uz(0, 11), len(1, 6);
  for (int b = 0; b < 25; ++b) {  // random blocks, some unknown
    const int x = ux(rng), y = uy(rng), z = uz(rng), l = len(rng);
    const CellState s = b % 5 == 0 ? CellState::kUnknown : CellState::kOccupied;
    for (int i = x; i < std::min(40, x + l); ++i)
      for (int j = y; j < std::min(30, y + l); ++j)
        for (int k = z; k < std::min(12, z + l); ++k) grid.set(i, j, k, s);
  }
  for (const bool smooth : {false, true}) {
    for (const UnknownPolicy policy : {UnknownPolicy::kFree, UnknownPolicy::kOccupied}) {
      EsdfOptions options;
      options.smooth = smooth;
      options.unknown_policy = policy;
      Esdf esdf(options);
      esdf.build(grid);
      const double worst = WorstL1Ratio(esdf, 12);
      EXPECT_LE(worst, 1.0 + 1e-6) << "smooth " << smooth << " policy " << static_cast<int>(policy);
      EXPECT_GT(worst, 0.5);
    }
  }
}

}  // namespace
}  // namespace tabv::mapping
