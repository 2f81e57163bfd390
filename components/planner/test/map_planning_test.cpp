// Planning on the sensed map (map_planning.hpp): a wall seen from the front, closing the planning
// window but for one gap, all behind its front face unseen. The unseen-side margin narrows the gap
// through unseen space; where it closes it the plan falls back to the map as seen.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "tabv/mapping/occupancy_map.hpp"
#include "tabv/planner/map_planning.hpp"

namespace tabv::planner {
namespace {

constexpr double kH = 0.1;        // voxel size
constexpr double kMargin = 0.3;   // unknown_near_occupied_m
constexpr double kWallX0 = 3.0;   // the wall's front face; it is 0.5 m thick
constexpr double kWallTop = 4.5;  // above the window: no way over

// No time budgets (a loaded machine must not change the outcome): expansions bound the search.
Planner MakePlanner() {
  SearchParams search;
  search.max_time_s = 600.0;
  RefinerOptions refiner;
  refiner.max_solver_time_s = 600.0;
  return Planner(PlannerLimits(), search, refiner, VerifyParams(), RetryParams(), model::VehicleParams());
}

// The map of one scan from (0, 0, 1) of the wall's voxels, |y| <= 7 m but for |y| < gap / 2: the
// rays clear the space in front of the wall, the voxels behind its front stay unknown, except the
// few rays to the wall's inside cross at the gap's front edges.
mapping::PackedOccupancyMap WallMap(double gap_m) {
  mapping::OccupancyMapOptions o;
  o.resolution_m = kH;
  mapping::OccupancyMap map(o);
  std::vector<Eigen::Vector3f> hits;
  for (double x = kWallX0 + kH / 2; x < kWallX0 + 0.5; x += kH) {
    for (double y = -7.0 + kH / 2; y < 7.0; y += kH) {
      if (std::abs(y) < gap_m / 2) continue;
      for (double z = kH / 2; z < kWallTop; z += kH) hits.emplace_back(x, y, z);
    }
  }
  map.insert(Eigen::Vector3d(0.0, 0.0, 1.0), hits, {});
  std::vector<std::uint8_t> binary;
  map.write_binary(&binary);
  return mapping::PackedOccupancyMap(binary.data(), binary.size(), o);
}

const Eigen::AlignedBox3d kWindow(Eigen::Vector3d(-2.0, -6.0, 0.0), Eigen::Vector3d(10.0, 6.0, 3.9));

StartState Start() {
  StartState s;
  s.p_W = Eigen::Vector3d(0.0, 0.0, 0.0);
  return s;
}

Goal GoalBehindTheWall() {  // on the ground, heading +x
  Goal g;
  g.p_W = Eigen::Vector3d(8.0, 0.0, 0.0);
  return g;
}

// Every sample of the trajectory in the wall's x range passes through the gap: |y| within the gap
// less the vehicle radius.
void ExpectThroughTheGap(const model::Trajectory& t, double gap_m) {
  int inside = 0;
  for (double s = 0.0; s <= t.duration_s(); s += 0.01) {
    Eigen::Vector3d d[5];
    t.flat_derivatives(s, d);
    const Eigen::Vector3d& p = d[0];
    if (p.x() < kWallX0 || p.x() > kWallX0 + 0.5) continue;
    ++inside;
    EXPECT_LT(std::abs(p.y()), gap_m / 2 - PlannerLimits().vehicle_radius_m + 1e-6) << "at t = " << s;
  }
  EXPECT_GT(inside, 0);
}

TEST(MapPlanning, MarginClosingTheGapFallsBackToTheMapAsSeen) {
  const double gap_m = 1.1;  // margin: the unseen part is left 0.5 m wide, closer to the wall than the radius
  const mapping::PackedOccupancyMap map = WallMap(gap_m);
  MapFields fields(kH, kMargin, mapping::EsdfOptions{});
  const Planner planner = MakePlanner();
  const MapPlanResult r = plan_on_map(planner, Start(), GoalBehindTheWall(), &map, kWindow, &fields);
  ASSERT_TRUE(r.plan.ok()) << r.plan.message;
  EXPECT_TRUE(r.fell_back);
  EXPECT_FALSE(r.unseen_margin);
  EXPECT_FALSE(r.margin_failure.empty());
  ExpectThroughTheGap(*r.plan.trajectory, gap_m);
  // The field returned is the map as seen: in the gap's unseen middle (y = 0.35, 0.2 m from the
  // wall's first voxel centre at 0.55 + h/2 - h/2) it is the distance to the wall, not inside the margin.
  EXPECT_NEAR(r.field->distance(Eigen::Vector3d(kWallX0 + 0.35, 0.35, 1.05)), 0.25, kH);

  // The same plan without the fallback is what the margin leaves: no way.
  const std::shared_ptr<EsdfField> with_margin = fields.build(&map, kWindow, true);
  EXPECT_LT(with_margin->distance(Eigen::Vector3d(kWallX0 + 0.35, 0.0, 1.05)), PlannerLimits().vehicle_radius_m);
  EXPECT_FALSE(planner.Plan(Start(), GoalBehindTheWall(), with_margin.get()).ok());
}

TEST(MapPlanning, MarginKeptWhenAWayRemains) {
  const double gap_m = 2.1;  // the margin leaves 1.5 m
  const mapping::PackedOccupancyMap map = WallMap(gap_m);
  MapFields fields(kH, kMargin, mapping::EsdfOptions{});
  const MapPlanResult r = plan_on_map(MakePlanner(), Start(), GoalBehindTheWall(), &map, kWindow, &fields);
  ASSERT_TRUE(r.plan.ok()) << r.plan.message;
  EXPECT_FALSE(r.fell_back);
  EXPECT_TRUE(r.unseen_margin);
  EXPECT_TRUE(r.margin_failure.empty());
  ExpectThroughTheGap(*r.plan.trajectory, gap_m - 2 * kMargin);
  // An unseen voxel 0.2 m from the wall's inside is an obstacle of this field (the wall's voxel
  // centres start at |y| = 1.05 + h / 2 ... here y = 0.85 is the centre of an unknown voxel).
  EXPECT_LE(r.field->distance(Eigen::Vector3d(kWallX0 + 0.35, 0.85, 1.05)), 0.0);
}

TEST(MapPlanning, NoWayAtAllIsTheMarginsFailure) {
  const mapping::PackedOccupancyMap map = WallMap(0.0);
  MapFields fields(kH, kMargin, mapping::EsdfOptions{});
  SearchParams search;
  search.max_expansions = 20000;  // the search fails by exhausting its bound either way
  const Planner planner(PlannerLimits(), search, RefinerOptions(), VerifyParams(), RetryParams(),
                        model::VehicleParams());
  const MapPlanResult r = plan_on_map(planner, Start(), GoalBehindTheWall(), &map, kWindow, &fields);
  EXPECT_FALSE(r.plan.ok());
  EXPECT_FALSE(r.fell_back);
  EXPECT_TRUE(r.unseen_margin);  // the failure reported is the first one, on the margin's field
  EXPECT_TRUE(r.margin_failure.empty());
  EXPECT_EQ(r.plan.trajectory, nullptr);
}

TEST(MapPlanning, WithoutAMapTheWindowIsFree) {
  MapFields fields(kH, kMargin, mapping::EsdfOptions{});
  const MapPlanResult r = plan_on_map(MakePlanner(), Start(), GoalBehindTheWall(), nullptr, kWindow, &fields);
  ASSERT_TRUE(r.plan.ok()) << r.plan.message;
  EXPECT_FALSE(r.unseen_margin);
  EXPECT_EQ(fields.last_occupied_voxels(), 0u);
  EXPECT_GE(r.field->distance(Eigen::Vector3d(kWallX0 + 0.25, 0.0, 1.0)), mapping::EsdfOptions{}.max_distance_m - kH);
}

TEST(MapPlanning, AHeldFieldSurvivesTheNextBuilds) {
  const mapping::PackedOccupancyMap map = WallMap(1.1);
  MapFields fields(kH, 0.0, mapping::EsdfOptions{});
  const Eigen::Vector3d p(kWallX0 - 0.55, 1.0, 1.05);  // 0.5 m in front of the wall's first voxel centres
  const std::shared_ptr<EsdfField> held = fields.build(&map, kWindow, false);
  EXPECT_NEAR(held->distance(p), 0.55, kH);
  // Two builds over a window that leaves out the wall (free space) would reuse both buffers.
  const Eigen::AlignedBox3d clear(Eigen::Vector3d(-4.0, -4.0, 0.0), Eigen::Vector3d(2.0, 4.0, 3.0));
  for (int i = 0; i < 2; ++i) {
    const std::shared_ptr<EsdfField> other = fields.build(nullptr, clear, false);
    EXPECT_GT(other->distance(Eigen::Vector3d(0.0, 0.0, 1.0)), 1.0);
  }
  EXPECT_NEAR(held->distance(p), 0.55, kH);
  EXPECT_EQ(held->bounds().min(), kWindow.min());
}

}  // namespace
}  // namespace tabv::planner
