// The ESDF against independent references: the analytic signed distance of boxes and cylinders
// (tabv::sim::World, exact), a brute-force transform on small random grids, and finite
// differences of its own interpolant for the gradient.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "tabv/mapping/esdf.hpp"
#include "tabv/sim/world.hpp"

namespace tabv::mapping {
namespace {

using sim::Obstacle;
using sim::World;

constexpr double kH = 0.1;

World one_obstacle_world(const Obstacle& o) { return World(sim::WorldInfo{}, {o}); }

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double c = a.dot(b) / (a.norm() * b.norm());
  return std::acos(std::clamp(c, -1.0, 1.0)) * 180.0 / M_PI;
}

// Analytic outward normal of the face nearest to p, if p is "away from edges": its nearest
// surface point lies on one face at least `margin` from that face's border (outside), or its
// nearest face is nearer than every other face by `margin` (inside). The ground is not a face.
bool box_face_normal(const Obstacle& o, const Eigen::Vector3d& p, double margin, Eigen::Vector3d* n_W) {
  const double c = std::cos(o.yaw_rad), s = std::sin(o.yaw_rad);
  const Eigen::Vector2d d = p.head<2>() - o.center_xy_m;
  const Eigen::Vector3d l(c * d.x() + s * d.y(), -s * d.x() + c * d.y(), p.z());
  const Eigen::Vector3d half(o.half_size_xy_m.x(), o.half_size_xy_m.y(), 0.0);
  const double top = o.top_z_m();
  Eigen::Vector3d n_l = Eigen::Vector3d::Zero();
  const bool out_x = std::abs(l.x()) > half.x(), out_y = std::abs(l.y()) > half.y(), out_z = l.z() > top;
  const int outside = int(out_x) + int(out_y) + int(out_z);
  if (outside > 1) return false;
  if (outside == 1) {
    if (out_x && std::abs(l.y()) < half.y() - margin && l.z() < top - margin) n_l.x() = l.x() > 0 ? 1 : -1;
    if (out_y && std::abs(l.x()) < half.x() - margin && l.z() < top - margin) n_l.y() = l.y() > 0 ? 1 : -1;
    if (out_z && std::abs(l.x()) < half.x() - margin && std::abs(l.y()) < half.y() - margin) n_l.z() = 1;
    if (n_l.isZero()) return false;
  } else {
    // Inside: the nearest of the five faces (the bottom stands on the ground and is no face).
    const double depth[5] = {half.x() - l.x(), half.x() + l.x(), half.y() - l.y(), half.y() + l.y(), top - l.z()};
    int best = 0;
    for (int a = 1; a < 5; ++a) best = depth[a] < depth[best] ? a : best;
    for (int a = 0; a < 5; ++a) {
      if (a != best && depth[a] - depth[best] < margin) return false;
    }
    if (l.z() < depth[best] + margin) return false;  // nearer to the bottom than to a face
    n_l[best / 2] = best == 4 ? 1.0 : (best % 2 == 0 ? 1.0 : -1.0);
  }
  *n_W = Eigen::Vector3d(c * n_l.x() - s * n_l.y(), s * n_l.x() + c * n_l.y(), n_l.z());
  return true;
}

bool cylinder_face_normal(const Obstacle& o, const Eigen::Vector3d& p, double margin, Eigen::Vector3d* n_W) {
  const Eigen::Vector2d d = p.head<2>() - o.center_xy_m;
  const double r = d.norm();
  const double top = o.top_z_m();
  if (r < 1.5 * margin) return false;  // the axis is a ridge of the field
  const Eigen::Vector3d radial(d.x() / r, d.y() / r, 0.0);
  const bool out_r = r > o.radius_m, out_z = p.z() > top;
  if (out_r && out_z) return false;
  if (out_r) {
    if (p.z() > top - margin) return false;
    *n_W = radial;
  } else if (out_z) {
    if (r > o.radius_m - margin) return false;
    *n_W = Eigen::Vector3d::UnitZ();
  } else {
    const double dr = o.radius_m - r, dz = top - p.z();
    if (std::abs(dr - dz) < margin || p.z() < std::min(dr, dz) + margin) return false;
    *n_W = dr < dz ? radial : Eigen::Vector3d::UnitZ();
  }
  return true;
}

struct PrimitiveCase {
  const char* name;
  Obstacle obstacle;
};

class EsdfPrimitive : public ::testing::TestWithParam<PrimitiveCase> {};

struct PathStats {
  int distances = 0, inside = 0, gradients = 0;
  double worst_distance = 0.0, worst_angle_near = 0.0, worst_angle_far = 0.0, sum_angle = 0.0;
};

// Distance and gradient of `esdf` against the analytic field at random points in the box (inside
// the obstacle too, except where the bottom would be the nearest face: the ground is no surface),
// the gradient only away from edges and at least 1.5 voxels from the surface.
PathStats check_against_analytic(const Esdf& esdf, const World& world, const Obstacle& o, double max_distance_m) {
  PathStats st;
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> ux(-2.7, 2.7), uz(0.05, 2.7);
  for (int n = 0; n < 20000; ++n) {
    const Eigen::Vector3d p(ux(rng), ux(rng), uz(rng));
    const double ref = world.signed_distance(p);
    if (ref > max_distance_m - 3 * kH) continue;
    Eigen::Vector3d n_face;
    const bool on_face = o.shape == Obstacle::Shape::kBox ? box_face_normal(o, p, 2 * kH, &n_face)
                                                          : cylinder_face_normal(o, p, 2 * kH, &n_face);
    if (ref < 0.0 && !on_face) continue;  // inside near the bottom or the medial surface
    Eigen::Vector3d grad;
    const double d = esdf.distance_and_gradient(p, &grad);
    st.worst_distance = std::max(st.worst_distance, std::abs(d - ref));
    EXPECT_NEAR(d, ref, kH) << "at " << p.transpose();
    ++st.distances;
    st.inside += ref < 0.0 ? 1 : 0;
    if (on_face && std::abs(ref) > 1.5 * kH) {
      const double a = angle_deg(grad, n_face);
      double& worst = std::abs(ref) < 0.5 ? st.worst_angle_near : st.worst_angle_far;
      worst = std::max(worst, a);
      st.sum_angle += a;
      ++st.gradients;
    }
  }
  return st;
}

// Two paths to the field of a known primitive. Ground truth (Esdf::from_world, exact values at
// the voxel centres): distance within one voxel, gradient within 10 deg. From the rasterised
// occupancy (Esdf::build, what the planner runs on the map): distance within one voxel; the
// gradient carries the voxel staircase of a binary grid (a rasterised disc of 6 voxels radius is
// a polygon whose edge normals are 10-20 deg apart), so it is bounded at about twice what is
// measured (printed below) and on average.
TEST_P(EsdfPrimitive, DistanceAndGradientAgainstAnalytic) {
  const Obstacle o = GetParam().obstacle;
  const World world = one_obstacle_world(o);
  const Eigen::Vector3d lo(-3.0, -3.0, 0.0), hi(3.0, 3.0, 3.0);
  EsdfOptions options;
  options.max_distance_m = 3.0;

  const Esdf truth = Esdf::from_world(world, lo, hi, kH, options);
  ASSERT_TRUE(truth.built());
  EXPECT_NEAR(truth.resolution_m(), kH, 1e-12);
  EXPECT_EQ(truth.size(), Eigen::Vector3i(60, 60, 30));
  const PathStats t = check_against_analytic(truth, world, o, options.max_distance_m);
  EXPECT_LT(t.worst_angle_near, 10.0);
  EXPECT_LT(t.worst_angle_far, 10.0);

  OccupancyGrid grid = OccupancyGrid::aligned(lo, hi, kH);
  rasterise_world(world, &grid);
  Esdf mapped(options);
  mapped.build(grid);
  const PathStats m = check_against_analytic(mapped, world, o, options.max_distance_m);
  EXPECT_LT(m.worst_angle_near, 45.0);
  EXPECT_LT(m.worst_angle_far, 25.0);
  EXPECT_LT(m.sum_angle / m.gradients, 8.0);

  for (const PathStats* s : {&t, &m}) {
    EXPECT_GT(s->distances, 5000);
    const bool thin = o.shape == Obstacle::Shape::kCylinder && o.radius_m < 0.4;  // inside is all near the axis
    EXPECT_GT(s->inside, thin ? -1 : 20);
    EXPECT_GT(s->gradients, 1000);
    std::printf(
        "%s %s: %d distances (%d inside), worst error %.4f m; %d gradients, worst angle %.2f deg "
        "(|d| < 0.5 m) %.2f deg (beyond), mean %.2f deg\n",
        GetParam().name, s == &t ? "from_world" : "from_grid", s->distances, s->inside, s->worst_distance, s->gradients,
        s->worst_angle_near, s->worst_angle_far, s->sum_angle / s->gradients);
  }
}

INSTANTIATE_TEST_SUITE_P(Primitives, EsdfPrimitive,
                         ::testing::Values(PrimitiveCase{"box", Obstacle::box({0.13, -0.21}, {1.6, 1.0}, 1.5, 0.0)},
                                           PrimitiveCase{"rotated_box",
                                                         Obstacle::box({0.13, -0.21}, {1.6, 1.0}, 1.5, 0.4)},
                                           PrimitiveCase{"cylinder", Obstacle::cylinder({0.07, 0.11}, 0.6, 1.8)},
                                           PrimitiveCase{"thin_cylinder", Obstacle::cylinder({-0.5, 0.4}, 0.25, 2.2)}),
                         [](const auto& test_info) { return std::string(test_info.param.name); });

// The gradient is the derivative of the interpolated distance (central differences).
TEST(Esdf, GradientMatchesFiniteDifferences) {
  const World world(sim::WorldInfo{},
                    {Obstacle::box({0.0, 0.0}, {1.0, 0.6}, 1.2, 0.3), Obstacle::cylinder({1.2, 1.0}, 0.4, 2.0)});
  const Esdf esdf = Esdf::from_world(world, {-2, -2, 0}, {2.5, 2.5, 2.5}, kH);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.9, 2.4), uz(0.1, 2.4);
  int checked = 0;
  for (int n = 0; n < 3000; ++n) {
    const Eigen::Vector3d p(u(rng), u(rng), uz(rng));
    // Away from the voxel-centre lattice planes, where the interpolant's derivative jumps.
    const Eigen::Vector3d frac = ((p - esdf.min_W()) / kH).array() - 0.5;
    const Eigen::Vector3d f = frac.array() - frac.array().floor();
    if ((f.array() < 1e-3).any() || (f.array() > 1 - 1e-3).any()) continue;
    Eigen::Vector3d g;
    esdf.distance_and_gradient(p, &g);
    const double eps = 1e-6;
    for (int a = 0; a < 3; ++a) {
      Eigen::Vector3d e = Eigen::Vector3d::Zero();
      e[a] = eps;
      const double fd = (esdf.distance(p + e) - esdf.distance(p - e)) / (2 * eps);
      EXPECT_NEAR(g[a], fd, 1e-5) << "axis " << a << " at " << p.transpose();
    }
    ++checked;
  }
  EXPECT_GT(checked, 2500);
}

// Squared-distance brute force on small random grids: the transform is exact at voxel centres,
// for both signs and both unknown policies, with truncation.
TEST(Esdf, ExactAgainstBruteForceOnRandomGrids) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 6; ++trial) {
    const Eigen::Vector3i n(7 + trial * 3, 19 - trial, 5 + trial);
    OccupancyGrid grid(Eigen::Vector3d(-0.3, 0.2, 0.0), n, 0.2);
    std::uniform_int_distribution<int> cell(0, 9);
    for (auto& c : grid.cells()) {
      const int r = cell(rng);
      c = r < 2 ? CellState::kOccupied : (r < 3 ? CellState::kUnknown : CellState::kFree);
    }
    for (UnknownPolicy policy : {UnknownPolicy::kFree, UnknownPolicy::kOccupied}) {
      EsdfOptions options;
      options.unknown_policy = policy;
      options.max_distance_m = trial % 2 == 0 ? 100.0 : 0.5;  // untruncated, truncated
      options.smooth = false;                                 // the exact transform
      Esdf esdf(options);
      esdf.build(grid);
      const auto is_obstacle = [&](CellState s) {
        return s == CellState::kOccupied || (policy == UnknownPolicy::kOccupied && s == CellState::kUnknown);
      };
      for (int k = 0; k < n.z(); ++k) {
        for (int j = 0; j < n.y(); ++j) {
          for (int i = 0; i < n.x(); ++i) {
            const bool obst = is_obstacle(grid.at(i, j, k));
            double best2 = 1e30;  // nearest voxel of the other set, squared voxels
            for (int c = 0; c < n.z(); ++c) {
              for (int b = 0; b < n.y(); ++b) {
                for (int a = 0; a < n.x(); ++a) {
                  if (is_obstacle(grid.at(a, b, c)) == obst) continue;
                  best2 = std::min(best2, double((a - i) * (a - i) + (b - j) * (b - j) + (c - k) * (c - k)));
                }
              }
            }
            const double h = grid.resolution_m();
            const double dist = std::min(std::sqrt(best2) * h, options.max_distance_m);
            const double expected = obst ? 0.5 * h - dist : dist - 0.5 * h;
            ASSERT_NEAR(esdf.voxel_distance(i, j, k), expected, 1e-5)
                << "trial " << trial << " policy " << to_string(policy) << " voxel " << i << " " << j << " " << k;
          }
        }
      }
    }
  }
}

// Unknown space: optimistic (kFree) treats it as no obstacle, conservative (kOccupied) as one;
// state() tells unknown apart either way.
TEST(Esdf, UnknownSpacePolicy) {
  OccupancyGrid grid(Eigen::Vector3d::Zero(), Eigen::Vector3i(40, 40, 20), kH, CellState::kFree);
  for (int k = 5; k < 15; ++k) {
    for (int j = 10; j < 30; ++j) {
      for (int i = 20; i < 40; ++i) grid.set(i, j, k, CellState::kUnknown);  // x >= 2 m unseen
    }
  }
  const Eigen::Vector3d in_unknown(3.0, 2.0, 1.0), before(1.5, 2.0, 1.0);
  EsdfOptions optimistic;
  optimistic.max_distance_m = 3.0;
  optimistic.smooth = false;  // exact values at the voxel centres
  Esdf a(optimistic);
  a.build(grid);
  EXPECT_NEAR(a.distance(in_unknown), 3.0 - 0.5 * kH, 1e-6);  // no obstacle anywhere: saturated
  EXPECT_NEAR(a.distance(before), 3.0 - 0.5 * kH, 1e-6);
  EXPECT_EQ(a.state(in_unknown), CellState::kUnknown);
  EXPECT_EQ(a.state(before), CellState::kFree);
  EsdfOptions conservative = optimistic;
  conservative.unknown_policy = UnknownPolicy::kOccupied;
  Esdf b(conservative);
  b.build(grid);
  EXPECT_NEAR(b.distance(in_unknown), -0.45, 1e-6);  // 0.5 m deep in the 1 m thick block
  EXPECT_NEAR(b.distance(before), 0.5, kH);          // 0.5 m before the unknown block's face at x = 2
  Eigen::Vector3d g;
  b.distance_and_gradient(before, &g);
  EXPECT_LT(angle_deg(g, Eigen::Vector3d(-1, 0, 0)), 5.0);
  EXPECT_EQ(b.state(in_unknown), CellState::kUnknown);
}

// Outside the box the query is clamped: value of the nearest point of the centre box, no
// gradient along the clamped axes. Non-finite queries give NaN.
TEST(Esdf, OutsideTheBoxAndBadQueries) {
  const World world(sim::WorldInfo{}, {Obstacle::cylinder({1.0, 1.0}, 0.3, 2.0)});
  const Esdf esdf = Esdf::from_world(world, {0, 0, 0}, {2, 2, 2}, kH);
  const Eigen::Vector3d inside(1.0, 1.95, 1.0), outside(1.0, 5.0, 1.0);
  EXPECT_FALSE(esdf.contains(outside));
  Eigen::Vector3d g_in, g_out;
  const double d_out = esdf.distance_and_gradient(outside, &g_out);
  EXPECT_DOUBLE_EQ(d_out, esdf.distance_and_gradient(inside, &g_in));
  EXPECT_EQ(g_out.y(), 0.0);
  EXPECT_DOUBLE_EQ(g_out.x(), g_in.x());
  EXPECT_EQ(esdf.state(outside), CellState::kUnknown);
  Eigen::Vector3d g;
  EXPECT_TRUE(std::isnan(esdf.distance_and_gradient({NAN, 1, 1}, &g)));
  EXPECT_TRUE(std::isnan(g.x()));
  EXPECT_TRUE(std::isnan(esdf.distance({1, INFINITY, 1})));
  EXPECT_TRUE(std::isnan(Esdf().distance({1, 1, 1})));  // not built
  EXPECT_THROW(Esdf(EsdfOptions{-1.0, UnknownPolicy::kFree, true, 1}), std::invalid_argument);
  EXPECT_THROW(Esdf(EsdfOptions{1.0, UnknownPolicy::kFree, true, 0}), std::invalid_argument);
  OccupancyGrid flat(Eigen::Vector3d::Zero(), Eigen::Vector3i(10, 10, 1), kH);
  Esdf e;
  EXPECT_THROW(e.build(flat), std::invalid_argument);
  EXPECT_THROW(OccupancyGrid(Eigen::Vector3d::Zero(), Eigen::Vector3i(10, 0, 3), kH), std::invalid_argument);
  EXPECT_THROW(OccupancyGrid(Eigen::Vector3d::Zero(), Eigen::Vector3i(10, 3, 3), 0.0), std::invalid_argument);
}

// The result does not depend on the number of threads.
TEST(Esdf, ThreadsGiveTheSameField) {
  const World world(sim::WorldInfo{},
                    {Obstacle::box({1.0, 0.3}, {1.0, 0.7}, 1.5, 0.2), Obstacle::cylinder({-1.0, -0.5}, 0.5, 2.5)});
  OccupancyGrid grid = OccupancyGrid::aligned({-3, -3, 0}, {3, 3, 3}, kH);
  rasterise_world(world, &grid);
  EsdfOptions one;
  EsdfOptions three = one;
  three.threads = 3;
  Esdf a(one), b(three);
  a.build(grid);
  b.build(grid);
  for (int k = 0; k < grid.size().z(); ++k) {
    for (int j = 0; j < grid.size().y(); ++j) {
      for (int i = 0; i < grid.size().x(); ++i) ASSERT_EQ(a.voxel_distance(i, j, k), b.voxel_distance(i, j, k));
    }
  }
}

// A window moved around keeps its buffers and equals a fresh build; a window sees the same
// field as the full map away from its border.
TEST(Esdf, MovingWindowEqualsFullMapAwayFromItsBorder) {
  const World world(sim::WorldInfo{},
                    {Obstacle::box({2.0, 0.0}, {1.0, 1.0}, 2.0), Obstacle::cylinder({6.0, 1.0}, 0.4, 2.5),
                     Obstacle::box({9.0, -1.0}, {0.6, 2.0}, 1.0, 0.5)});
  EsdfOptions options;
  options.max_distance_m = 1.0;
  OccupancyGrid full_grid = OccupancyGrid::aligned({-2, -4, 0}, {12, 4, 3}, kH);
  rasterise_world(world, &full_grid);
  Esdf full(options);
  full.build(full_grid);
  Esdf window(options);
  OccupancyGrid grid;
  std::size_t bytes = 0;
  for (double cx : {2.0, 5.0, 8.0}) {
    grid = OccupancyGrid::aligned({cx - 3, -3, 0}, {cx + 3, 3, 3}, kH, CellState::kFree);
    rasterise_world(world, &grid);
    window.build(grid);
    if (bytes == 0) bytes = window.memory_bytes();
    EXPECT_EQ(window.memory_bytes(), bytes);  // same size: no reallocation
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-1.8, 1.8), uz(0.1, 2.9);
    for (int n = 0; n < 500; ++n) {
      const Eigen::Vector3d p(cx + u(rng), u(rng), uz(rng));  // >= max_distance from the border
      EXPECT_NEAR(window.distance(p), full.distance(p), 1e-5) << p.transpose();
    }
  }
}

}  // namespace
}  // namespace tabv::mapping
