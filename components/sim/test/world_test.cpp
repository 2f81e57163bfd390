// World geometry: signed distances, gradients and ray casts against closed-form values, and the
// grid-accelerated queries against brute force over every obstacle.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <vector>

#include "tabv/sim/random.hpp"
#include "tabv/sim/world.hpp"
#include "tabv/sim/world_file.hpp"

namespace tabv::sim {
namespace {

constexpr double kPi = 3.141592653589793;

World small_forest(std::uint64_t seed) {
  WorldInfo info;
  info.name = "test_forest";
  info.bounds.min_xy_m = {-8.0, -8.0};
  info.bounds.max_xy_m = {8.0, 8.0};
  info.ceiling_m = 2.5;
  info.start_xy_m = Eigen::Vector2d(-6.0, -6.0);
  info.goal_xy_m = Eigen::Vector2d(6.0, 6.0);
  ForestParams p;
  p.pillar_density_per_m2 = 0.2;
  p.fence_count = 1;
  return generate_forest(info, p, seed);
}

TEST(ObstacleGeometry, BoxSignedDistanceClosedForm) {
  // 2 x 1 x 3 box centred at (1, 2), base at z = 0.
  const Obstacle b = Obstacle::box({1.0, 2.0}, {2.0, 1.0}, 3.0);
  EXPECT_NEAR(obstacle_signed_distance(b, {3.5, 2.0, 1.0}), 1.5, 1e-12);                         // off the +x face
  EXPECT_NEAR(obstacle_signed_distance(b, {1.0, 2.0, 4.0}), 1.0, 1e-12);                         // above the top
  EXPECT_NEAR(obstacle_signed_distance(b, {3.0, 3.5, 1.0}), std::hypot(1.0, 1.0), 1e-12);        // edge
  EXPECT_NEAR(obstacle_signed_distance(b, {3.0, 3.5, 5.0}), std::sqrt(1.0 + 1.0 + 4.0), 1e-12);  // corner
  EXPECT_NEAR(obstacle_signed_distance(b, {1.2, 2.0, 1.5}), -0.5, 1e-12);  // inside, nearest y faces
}

TEST(ObstacleGeometry, YawedBoxMatchesRotatedPoint) {
  const double yaw = 0.7;
  const Obstacle b = Obstacle::box({0.5, -1.0}, {1.2, 0.4}, 2.0, yaw);
  // A point 1 m beyond the box's own +x face, expressed in W.
  const Eigen::Vector2d local(0.6 + 1.0, 0.1);
  const Eigen::Vector2d w = Eigen::Vector2d(0.5, -1.0) + Eigen::Rotation2Dd(yaw) * local;
  EXPECT_NEAR(obstacle_signed_distance(b, {w.x(), w.y(), 1.0}), 1.0, 1e-12);
}

TEST(ObstacleGeometry, CylinderSignedDistanceClosedForm) {
  const Obstacle c = Obstacle::cylinder({-1.0, 0.0}, 0.5, 2.0, 0.5);  // z in [0.5, 2.5]
  EXPECT_NEAR(obstacle_signed_distance(c, {1.0, 0.0, 1.0}), 1.5, 1e-12);
  EXPECT_NEAR(obstacle_signed_distance(c, {-1.0, 0.0, 3.0}), 0.5, 1e-12);
  EXPECT_NEAR(obstacle_signed_distance(c, {-1.0, 0.0, 0.0}), 0.5, 1e-12);                  // below the floating base
  EXPECT_NEAR(obstacle_signed_distance(c, {0.5, 0.0, 3.5}), std::hypot(1.0, 1.0), 1e-12);  // rim
  EXPECT_NEAR(obstacle_signed_distance(c, {-0.8, 0.0, 1.5}), -0.3, 1e-12);
}

TEST(ObstacleGeometry, GradientMatchesFiniteDifferences) {
  const std::vector<Obstacle> shapes = {Obstacle::box({0.0, 0.0}, {1.0, 0.6}, 1.5, 0.4, 0.2),
                                        Obstacle::cylinder({0.0, 0.0}, 0.4, 1.2, 0.1)};
  Rng rng(3);
  const double h = 1e-6;
  int checked = 0;
  for (const Obstacle& o : shapes) {
    for (int k = 0; k < 400; ++k) {
      const Eigen::Vector3d p(rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5), rng.uniform(-0.5, 2.5));
      Eigen::Vector3d g;
      obstacle_signed_distance(o, p, &g);
      Eigen::Vector3d fd;
      for (int i = 0; i < 3; ++i) {
        Eigen::Vector3d dp = Eigen::Vector3d::Zero();
        dp[i] = h;
        fd[i] = (obstacle_signed_distance(o, p + dp) - obstacle_signed_distance(o, p - dp)) / (2 * h);
      }
      EXPECT_LT((fd - g).norm(), 1e-6) << "shape " << to_string(o.shape) << " at " << p.transpose();
      ++checked;
    }
  }
  EXPECT_EQ(checked, 800);
}

TEST(ObstacleGeometry, RayIntersectionClosedForm) {
  const Obstacle b = Obstacle::box({5.0, 0.0}, {2.0, 2.0}, 1.0);
  double t = 0.0;
  ASSERT_TRUE(intersect_ray(b, {0.0, 0.0, 0.5}, {1.0, 0.0, 0.0}, 10.0, &t));
  EXPECT_NEAR(t, 4.0, 1e-12);
  EXPECT_FALSE(intersect_ray(b, {0.0, 0.0, 1.5}, {1.0, 0.0, 0.0}, 10.0, &t));  // passes above
  EXPECT_FALSE(intersect_ray(b, {0.0, 0.0, 0.5}, {1.0, 0.0, 0.0}, 3.9, &t));   // out of range
  ASSERT_TRUE(intersect_ray(b, {5.0, 0.0, 0.5}, {0.0, 1.0, 0.0}, 10.0, &t));   // from inside
  EXPECT_EQ(t, 0.0);
  // Down onto the top face at 45 degrees.
  const Eigen::Vector3d d = Eigen::Vector3d(1.0, 0.0, -1.0).normalized();
  ASSERT_TRUE(intersect_ray(b, {4.0, 0.0, 2.0}, d, 10.0, &t));
  EXPECT_NEAR(t, std::sqrt(2.0), 1e-12);

  const Obstacle c = Obstacle::cylinder({0.0, 3.0}, 0.5, 2.0);
  ASSERT_TRUE(intersect_ray(c, {0.0, 0.0, 1.0}, {0.0, 1.0, 0.0}, 10.0, &t));
  EXPECT_NEAR(t, 2.5, 1e-12);
  // Tangent-ish miss and an off-centre hit: chord geometry.
  EXPECT_FALSE(intersect_ray(c, {0.51, 0.0, 1.0}, {0.0, 1.0, 0.0}, 10.0, &t));
  ASSERT_TRUE(intersect_ray(c, {0.3, 0.0, 1.0}, {0.0, 1.0, 0.0}, 10.0, &t));
  EXPECT_NEAR(t, 3.0 - std::sqrt(0.25 - 0.09), 1e-12);
  // Vertical ray onto the top cap.
  ASSERT_TRUE(intersect_ray(c, {0.1, 3.1, 5.0}, {0.0, 0.0, -1.0}, 10.0, &t));
  EXPECT_NEAR(t, 3.0, 1e-12);
}

TEST(World, GroundRayAndOccupancy) {
  const World empty;
  const double pitch = 0.3;
  const Eigen::Vector3d d(std::cos(pitch), 0.0, -std::sin(pitch));
  const RayHit hit = empty.cast_ray({0.0, 0.0, 1.2}, d, 100.0, true);
  ASSERT_TRUE(hit.hit);
  EXPECT_EQ(hit.obstacle_index, RayHit::kGround);
  EXPECT_NEAR(hit.distance_m, 1.2 / std::sin(pitch), 1e-12);
  EXPECT_FALSE(empty.cast_ray({0.0, 0.0, 1.2}, d, 100.0, false).hit);
  EXPECT_FALSE(empty.cast_ray({0.0, 0.0, 1.2}, d, 1.0, true).hit);  // ground beyond the range
  EXPECT_TRUE(empty.is_occupied({0.0, 0.0, -0.01}));
  EXPECT_FALSE(empty.is_occupied({0.0, 0.0, 0.01}));
  EXPECT_EQ(empty.signed_distance({1.0, 2.0, 3.0}), std::numeric_limits<double>::infinity());
}

TEST(World, OccupancyWithInflation) {
  WorldInfo info;
  const World w(info, {Obstacle::cylinder({0.0, 0.0}, 0.5, 1.0)});
  EXPECT_TRUE(w.is_occupied({0.2, 0.0, 0.5}));
  EXPECT_FALSE(w.is_occupied({0.7, 0.0, 0.5}));
  EXPECT_TRUE(w.is_occupied({0.7, 0.0, 0.5}, 0.25));
  EXPECT_FALSE(w.is_occupied({0.0, 0.0, 1.3}, 0.25));
  EXPECT_TRUE(w.is_occupied({0.0, 0.0, 1.2}, 0.25));
}

TEST(World, SignedDistanceEqualsBruteForceInForest) {
  const World w = small_forest(5);
  ASSERT_GT(w.obstacles().size(), 40u);
  Rng rng(11);
  for (int k = 0; k < 2000; ++k) {
    // Include points far outside the map and high above it.
    const Eigen::Vector3d p(rng.uniform(-15.0, 15.0), rng.uniform(-15.0, 15.0), rng.uniform(-1.0, 6.0));
    double brute = std::numeric_limits<double>::infinity();
    for (const Obstacle& o : w.obstacles()) brute = std::min(brute, obstacle_signed_distance(o, p));
    Eigen::Vector3d g;
    const double d = w.signed_distance(p, &g);
    ASSERT_DOUBLE_EQ(d, brute) << "at " << p.transpose();
    EXPECT_NEAR(g.norm(), 1.0, 1e-9);
    EXPECT_EQ(w.is_occupied(p, 0.3), p.z() < 0.0 || brute <= 0.3);
  }
}

TEST(World, RayCastEqualsBruteForceAndLandsOnSurfaces) {
  const World w = small_forest(6);
  Rng rng(12);
  int hits = 0;
  for (int k = 0; k < 3000; ++k) {
    const Eigen::Vector3d o(rng.uniform(-9.0, 9.0), rng.uniform(-9.0, 9.0), rng.uniform(0.0, 4.0));
    const double az = rng.uniform(-kPi, kPi);
    const double el = rng.uniform(-0.8, 0.8);
    const Eigen::Vector3d d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    const double range = 8.0;
    double brute = std::numeric_limits<double>::infinity();
    for (const Obstacle& ob : w.obstacles()) {
      double t = 0.0;
      if (intersect_ray(ob, o, d, range, &t)) brute = std::min(brute, t);
    }
    if (d.z() < 0.0 && -o.z() / d.z() <= range) brute = std::min(brute, -o.z() / d.z());
    const RayHit hit = w.cast_ray(o, d, range, true);
    if (!std::isfinite(brute)) {
      EXPECT_FALSE(hit.hit);
      continue;
    }
    ASSERT_TRUE(hit.hit);
    EXPECT_NEAR(hit.distance_m, brute, 1e-9);
    if (hit.distance_m > 0.0) {
      ++hits;
      // Independent check through the signed distance: the hit point is on a surface and the ray
      // before it is in free space.
      const Eigen::Vector3d p = o + hit.distance_m * d;
      const double sd = hit.obstacle_index == RayHit::kGround ? p.z() : w.signed_distance(p);
      EXPECT_NEAR(sd, 0.0, 1e-9);
      for (double f : {0.25, 0.5, 0.9}) {
        const Eigen::Vector3d q = o + f * hit.distance_m * d;
        EXPECT_FALSE(w.is_occupied(q)) << "ray passes through an obstacle before its hit";
      }
    }
  }
  EXPECT_GT(hits, 1000);
}

TEST(World, ObstaclesNearIsExact) {
  const World w = small_forest(7);
  Rng rng(13);
  std::vector<int> near;
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector2d c(rng.uniform(-8.0, 8.0), rng.uniform(-8.0, 8.0));
    near.clear();
    w.obstacles_near(c, 2.0, &near);
    std::vector<int> brute;
    for (std::size_t i = 0; i < w.obstacles().size(); ++i) {
      const Obstacle& o = w.obstacles()[i];
      const Eigen::Vector3d p(c.x(), c.y(), o.base_z_m + 0.5 * o.height_m);
      if (obstacle_signed_distance(o, p) <= 2.0) brute.push_back(static_cast<int>(i));
    }
    EXPECT_EQ(near, brute);
  }
}

TEST(World, RejectsInvalidObstacle) {
  WorldInfo info;
  info.name = "bad";
  try {
    World w(info, {Obstacle::cylinder({0.0, 0.0}, 0.5, 1.0), Obstacle::cylinder({0.0, 0.0}, -0.5, 1.0)});
    FAIL() << "expected an exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("obstacle 1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("radius_m"), std::string::npos) << e.what();
  }
}

// Found by fuzz/fuzz_world (corpus: regression_many_large_boxes.yaml): 700 boxes of 10 km over a
// 4 M-cell index made 2.8e9 index entries (an int overflow, over 10 s of filling). The index now
// grows its cells; the queries stay exact.
TEST(World, ManyLargeObstaclesBuildQuicklyAndStayExact) {
  WorldInfo info;
  info.name = "many_large";
  info.bounds.min_xy_m = {0.0, 0.0};
  info.bounds.max_xy_m = {1.0, 1.0};
  std::vector<Obstacle> boxes;
  for (int i = 0; i < 700; ++i) boxes.push_back(Obstacle::box({0.01 * i, 0.0}, {1e4, 1e4}, 1.0 + 0.001 * i));
  const auto t0 = std::chrono::steady_clock::now();
  const World w(info, boxes, 0.001);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(0.5, 0.5, 0.5), Eigen::Vector3d(3e3, -2e3, 1.5), Eigen::Vector3d(-6e3, 6e3, 2.0)}) {
    double brute = std::numeric_limits<double>::infinity();
    for (const Obstacle& o : boxes) brute = std::min(brute, obstacle_signed_distance(o, p));
    EXPECT_DOUBLE_EQ(w.signed_distance(p), brute) << p.transpose();
  }
}

}  // namespace
}  // namespace tabv::sim
