// Analytic distance field: known distances and the gradient against finite differences.
#include "tabv/planner/distance_field.hpp"

#include <algorithm>
#include <cstdint>
#include <random>

#include <gtest/gtest.h>

namespace tabv::planner {
namespace {

PrimitiveField MakeField() {
  PrimitiveField f(Eigen::AlignedBox3d(Eigen::Vector3d(-5, -5, 0), Eigen::Vector3d(5, 5, 3)));
  f.add_box({Eigen::Vector3d(1, -1, 0), Eigen::Vector3d(2, 1, 1)});
  f.add_cylinder({Eigen::Vector2d(-2, 0), 0.5, 0.0, 2.0});
  return f;
}

TEST(DistanceFieldTest, KnownDistances) {
  const PrimitiveField f = MakeField();
  EXPECT_NEAR(f.distance(Eigen::Vector3d(0, 0, 0.5)), 1.0, 1e-12);           // 1 m in front of the box face
  EXPECT_NEAR(f.distance(Eigen::Vector3d(1.5, 0, 0.5)), -0.5, 1e-12);        // inside the box, 0.5 m from faces
  EXPECT_NEAR(f.distance(Eigen::Vector3d(1.5, 0, 2.0)), 1.0, 1e-12);         // 1 m above the box
  EXPECT_NEAR(f.distance(Eigen::Vector3d(3, 2, 1)), std::sqrt(2.0), 1e-12);  // off the edge
  EXPECT_NEAR(f.distance(Eigen::Vector3d(-2, 1.5, 1.0)), 1.0, 1e-12);        // beside the cylinder
  EXPECT_NEAR(f.distance(Eigen::Vector3d(-2, 0, 2.5)), 0.5, 1e-12);          // above the cylinder
  EXPECT_NEAR(f.distance(Eigen::Vector3d(-2, 0.3, 1.0)), -0.2, 1e-12);       // inside the cylinder
}

TEST(DistanceFieldTest, GradientMatchesFiniteDifferences) {
  const PrimitiveField f = MakeField();
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> ux(-4, 4), uz(0, 3);
  const double h = 1e-6;
  for (int n = 0; n < 200; ++n) {
    const Eigen::Vector3d p(ux(rng), ux(rng), uz(rng));
    // Skip points where the two obstacles are (nearly) equally far: the union has a kink there.
    const double d_box = box_distance(f.boxes()[0], p, nullptr);
    const double d_cyl = cylinder_distance(f.cylinders()[0], p, nullptr);
    if (std::abs(d_box - d_cyl) < 1e-3) continue;
    Eigen::Vector3d g;
    f.distance_and_gradient(p, &g);
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(k) * h;
      const double fd = (f.distance(p + e) - f.distance(p - e)) / (2 * h);
      EXPECT_NEAR(g[k], fd, 1e-5) << "at " << p.transpose();
    }
  }
}

TEST(SampledFieldTest, MatchesTheSourceAndItsOwnGradient) {
  const PrimitiveField source = MakeField();
  const SampledField grid(source, 0.1);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> ux(-4, 4), uz(0.05, 2.95);
  const double h = 1e-6;
  for (int n = 0; n < 200; ++n) {
    const Eigen::Vector3d p(ux(rng), ux(rng), uz(rng));
    // Trilinear interpolation of a 1-Lipschitz field: error below the cell diagonal.
    EXPECT_NEAR(grid.distance(p), source.distance(p), 0.1 * std::sqrt(3.0));
    Eigen::Vector3d g;
    grid.distance_and_gradient(p, &g);
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(k) * h;
      const double fd = (grid.distance(p + e) - grid.distance(p - e)) / (2 * h);
      EXPECT_NEAR(g[k], fd, 1e-4) << "at " << p.transpose();
    }
  }
  EXPECT_TRUE(SampledField(PrimitiveField(Eigen::AlignedBox3d()), 0.1).bounds().isEmpty());
}

// The search skips the samples of a primitive that cannot reach an obstacle (DistanceField's
// contract |d(p) - d(q)| <= |p - q|_1): every field it plans on must keep it, including near and
// inside the obstacles and outside the bounds.
template <class F>
void ExpectL1Lipschitz(const F& field, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(-6, 6), uz(-0.5, 3.5), step(-0.8, 0.8);
  double worst = 0.0;
  for (int n = 0; n < 20000; ++n) {
    const Eigen::Vector3d p(ux(rng), ux(rng), uz(rng));
    const Eigen::Vector3d q = p + Eigen::Vector3d(step(rng), step(rng), step(rng));
    const double ratio = std::abs(field.distance(p) - field.distance(q)) / (p - q).lpNorm<1>();
    worst = std::max(worst, ratio);
  }
  EXPECT_LE(worst, 1.0 + 1e-6);
  EXPECT_GT(worst, 0.5);  // the sample does probe steep places
}

TEST(DistanceFieldTest, ChangesAtMostByTheL1Distance) {
  ExpectL1Lipschitz(MakeField(), 3);
  ExpectL1Lipschitz(SampledField(MakeField(), 0.1), 4);
  ExpectL1Lipschitz(SampledField(MakeField(), 0.25), 5);
}

}  // namespace
}  // namespace tabv::planner
