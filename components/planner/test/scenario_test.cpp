// Scenario tests of the whole planner on analytic worlds (issue 12): fence -> fly over and land;
// low wall -> drive around; goal behind -> turn without lateral motion; reversing when allowed.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

#include <gtest/gtest.h>

#include "tabv/planner/planner.hpp"
#include "tabv/planner/replanner.hpp"
#include "tabv/planner/scenarios.hpp"

namespace tabv::planner {
namespace {

constexpr double kPi = 3.14159265358979323846;

// No time budgets in tests (a loaded machine must not change the outcome): expansions bound the search,
// iterations the refinement.
Planner MakePlanner(const PlannerLimits& limits = PlannerLimits(), RefinerOptions refiner = RefinerOptions()) {
  SearchParams search;
  search.max_time_s = 600.0;
  refiner.max_solver_time_s = 600.0;
  return Planner(limits, search, refiner, VerifyParams(), RetryParams(), model::VehicleParams());
}

StartState GroundStart(double x, double y, double heading) {
  StartState s;
  s.p_W = Eigen::Vector3d(x, y, 0.0);
  s.heading_rad = heading;
  return s;
}

Goal GroundGoal(double x, double y, double heading) {
  Goal g;
  g.p_W = Eigen::Vector3d(x, y, 0.0);
  g.heading_rad = heading;
  return g;
}

void Print(const char* name, const PlanResult& r) {
  std::cout << name << ": " << ToString(r.status) << " " << r.message << " | search " << ToString(r.search.status)
            << " " << r.search.expanded_nodes << " nodes (" << r.search.expanded_aerial_nodes << " aerial) "
            << r.search.time_s * 1e3 << " ms, path " << r.search.path.size() << " | " << r.refine.BriefReport()
            << " | attempts " << r.attempts << " | verify: v " << r.verify.max_speed_mps << " a "
            << r.verify.max_accel_mps2 << " w " << r.verify.max_heading_rate_radps << " dw "
            << r.verify.max_heading_accel_radps2 << " clr " << r.verify.min_clearance_m << " dz "
            << r.verify.max_ground_deviation_m << " Fn " << r.verify.min_normal_force_N << " flight "
            << r.verify.flight_time_s << " s" << std::endl;
  for (const std::string& reason : r.attempt_reasons) std::cout << "  rejected: " << reason << std::endl;
  std::cout << "  path:";
  for (const PathPoint& p : r.search.path) {
    std::cout << " (" << (p.piece_mode == Mode::kAerial ? "A" : "T") << " " << p.p_W.x() << "," << p.p_W.y() << ","
              << p.p_W.z() << ")";
  }
  std::cout << std::endl;
}

TEST(ScenarioTest, FenceIsFlownOverAndTheVehicleLandsAfterIt) {
  const PrimitiveField world = fence_world();
  const Planner planner = MakePlanner();
  const PlanResult r = planner.Plan(GroundStart(0, 0, 0), GroundGoal(10, 0, 0), &world);
  Print("fence", r);
  ASSERT_TRUE(r.ok()) << r.message;
  const model::Trajectory& traj = *r.trajectory;
  // Over the fence (x = 5) the vehicle is in the air, above the fence top plus the vehicle radius.
  bool crossed = false;
  Eigen::Vector3d d[5];
  for (double t = 0.0; t <= traj.duration_s(); t += 0.01) {
    traj.flat_derivatives(t, d);
    if (std::abs(d[0].x() - 5.0) < 0.1) {
      crossed = true;
      EXPECT_EQ(traj.mode_at(t), Mode::kAerial) << "t = " << t;
      EXPECT_GT(d[0].z(), 1.0 + PlannerLimits().vehicle_radius_m) << "t = " << t;
    }
  }
  EXPECT_TRUE(crossed);
  // It lands after the fence and arrives driving.
  EXPECT_EQ(traj.pieces().front().mode, Mode::kTerrestrial);
  EXPECT_EQ(traj.pieces().back().mode, Mode::kTerrestrial);
  double t_last_aerial = 0.0, t = 0.0;
  for (const auto& piece : traj.pieces()) {
    t += piece.duration_s;
    if (piece.mode == Mode::kAerial) t_last_aerial = t;
  }
  traj.flat_derivatives(t_last_aerial, d);
  EXPECT_GT(d[0].x(), 5.1);
  traj.flat_derivatives(traj.duration_s(), d);
  EXPECT_NEAR(d[0].x(), 10.0, 1e-6);
  // Flies only where it must: it drives off and arrives driving (the climb over a 1 m fence with
  // d_s = 0.5 m takes about 2.5 m at the search's 0.8 x limits).
  for (double ts = 0.0; ts <= traj.duration_s(); ts += 0.01) {
    traj.flat_derivatives(ts, d);
    if (d[0].x() < 1.0 || d[0].x() > 9.5) {
      EXPECT_EQ(traj.mode_at(ts), Mode::kTerrestrial) << "x = " << d[0].x();
    }
  }
  EXPECT_LT(r.verify.flight_time_s, 0.75 * traj.duration_s());
}

// A fence across the fenced area, with room to drive around it only outside the fence: with the
// geofence the window is clipped (Replanner::window) and the plan flies over, staying inside;
// without it the plan drives around the fence's end.
TEST(ScenarioTest, GeofenceAcrossTheWayIsFlownOverNotDrivenAround) {
  ReplanParams params;
  params.window_margin_m = 4.0;
  const Eigen::Vector3d start(0, 0, 0), goal(10, 0, 0);
  const Planner planner = MakePlanner();
  auto plan_in = [&](const Eigen::AlignedBox3d& window) {
    PrimitiveField field(window);
    field.add_box({Eigen::Vector3d(4.9, -3.0, 0.0), Eigen::Vector3d(5.1, 3.0, 1.0)});
    return planner.Plan(GroundStart(0, 0, 0), GroundGoal(10, 0, 0), &field);
  };
  const double top = PlannerLimits().max_flight_height_m + 1.0;
  auto max_abs_y = [](const PlanResult& r) {
    double y = 0.0;
    Eigen::Vector3d d[5];
    for (double t = 0.0; t <= r.trajectory->duration_s(); t += 0.01) {
      r.trajectory->flat_derivatives(t, d);
      y = std::max(y, std::abs(d[0].y()));
    }
    return y;
  };
  const PlanResult open = plan_in(Replanner(params, 0.35).window(start, goal, 0.0, top));
  Print("geofence (none)", open);
  ASSERT_TRUE(open.ok()) << open.message;
  EXPECT_GT(max_abs_y(open), 3.0);  // round the fence's end
  params.geofence.min_xy_m = Eigen::Vector2d(-1, -3);
  params.geofence.max_xy_m = Eigen::Vector2d(11, 3);
  const PlanResult fenced = plan_in(Replanner(params, 0.35).window(start, goal, 0.0, top));
  Print("geofence", fenced);
  ASSERT_TRUE(fenced.ok()) << fenced.message;
  EXPECT_GT(fenced.verify.flight_time_s, 0.0);
  EXPECT_LT(max_abs_y(fenced), 3.0 + 0.05);
}

// The takeoff point of the refined trajectory (the start of its first aerial piece) and of the
// search path (the last point before its first aerial primitive).
Eigen::Vector3d RefinedTakeoff(const PlanResult& r) {
  double t = 0.0;
  for (const auto& piece : r.trajectory->pieces()) {
    if (piece.mode == Mode::kAerial) break;
    t += piece.duration_s;
  }
  Eigen::Vector3d d[5];
  r.trajectory->flat_derivatives(t, d);
  return d[0];
}
Eigen::Vector3d SearchTakeoff(const PlanResult& r) {
  for (std::size_t k = 1; k < r.search.path.size(); ++k) {
    if (r.search.path[k].piece_mode == Mode::kAerial) return r.search.path[k - 1].p_W;
  }
  return Eigen::Vector3d::Constant(std::nan(""));
}

// RefinerOptions::fix_mode_switches (off by default): the takeoff stays at the search's point. Free
// (the default), the refiner
// moves it (here about 1 m earlier; in the fence20 navigation, seed 1, it moved to 0.68 m before
// the fence, and the realistic plant's wheel hit the fence in that climb).
TEST(ScenarioTest, FixModeSwitchesKeepsTheSearchsTakeoff) {
  const PrimitiveField world = fence_world();
  PlannerLimits limits;  // config/navigation.yaml's
  limits.max_speed_mps = 1.5;
  limits.max_accel_mps2 = 1.0;
  limits.safety_distance_m = 0.6;
  RefinerOptions fixed_switches;
  fixed_switches.fix_mode_switches = true;
  const PlanResult fixed = MakePlanner(limits, fixed_switches).Plan(GroundStart(0, 0, 0), GroundGoal(10, 0, 0), &world);
  ASSERT_TRUE(fixed.ok()) << fixed.message;
  const Eigen::Vector3d search = SearchTakeoff(fixed);
  EXPECT_LT((RefinedTakeoff(fixed) - search).head<2>().norm(), 1e-9) << search.transpose();
  RefinerOptions free_switches;
  free_switches.fix_mode_switches = false;
  const PlanResult free = MakePlanner(limits, free_switches).Plan(GroundStart(0, 0, 0), GroundGoal(10, 0, 0), &world);
  ASSERT_TRUE(free.ok()) << free.message;
  std::printf("takeoff x: search %.3f, fixed %.3f, free %.3f m (fence at 4.9)\n", search.x(), RefinedTakeoff(fixed).x(),
              RefinedTakeoff(free).x());
  EXPECT_GT((RefinedTakeoff(free) - SearchTakeoff(free)).head<2>().norm(), 0.1);  // measured 1.0 m
}

TEST(ScenarioTest, LowWallIsDrivenAround) {
  const PrimitiveField world = low_wall_world();
  const Planner planner = MakePlanner();
  const PlanResult r = planner.Plan(GroundStart(0, 0, 0), GroundGoal(8, 0, 0), &world);
  Print("low wall", r);
  ASSERT_TRUE(r.ok()) << r.message;
  for (const auto& piece : r.trajectory->pieces()) EXPECT_EQ(piece.mode, Mode::kTerrestrial);
  EXPECT_GT(r.verify.min_clearance_m, PlannerLimits().vehicle_radius_m);
  EXPECT_LT(r.verify.max_ground_deviation_m, 0.05);
}

// A corridor narrower than 2 d_s (walls 0.48 m from its axis, d_s = 0.5 m, radius 0.35 m) too
// tall to fly over, the only way to the goal (the walls close the map's width): the search at d_s
// finds no path, the narrow search (radius + 0.1 m) drives through. Without it (a margin that
// reaches d_s) the plan fails.
TEST(ScenarioTest, GapNarrowerThanTheSafetyDistanceIsDrivenThroughByTheNarrowSearch) {
  PrimitiveField world(Eigen::AlignedBox3d(Eigen::Vector3d(-3, -4, 0), Eigen::Vector3d(12, 4, 3.5)));
  world.add_box({Eigen::Vector3d(3, 0.48, 0), Eigen::Vector3d(5, 4.5, 5)});
  world.add_box({Eigen::Vector3d(3, -4.5, 0), Eigen::Vector3d(5, -0.48, 5)});
  const Planner planner = MakePlanner();
  const PlanResult r = planner.Plan(GroundStart(0, 0, 0), GroundGoal(8, 0, 0), &world);
  Print("narrow gap", r);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_FALSE(r.attempt_reasons.empty());
  EXPECT_NE(r.attempt_reasons.front().find("no path at d_s"), std::string::npos);
  EXPECT_GT(r.verify.min_clearance_m, PlannerLimits().vehicle_radius_m);

  SearchParams search;
  search.max_time_s = 600.0;
  RefinerOptions refiner;
  refiner.max_solver_time_s = 600.0;
  RetryParams no_narrow;
  no_narrow.narrow_clearance_margin_m = PlannerLimits().safety_distance_m - PlannerLimits().vehicle_radius_m;
  const Planner strict(PlannerLimits(), search, refiner, VerifyParams(), no_narrow, model::VehicleParams());
  EXPECT_EQ(strict.Plan(GroundStart(0, 0, 0), GroundGoal(8, 0, 0), &world).status, PlanStatus::kNoPath);
}

// A start inside d_s of a wall (0.45 m: a stop next to an obstacle seen late) is planned from at
// d_s, without the narrow search: a path inside d_s may not close in, and need not leave d_s in one
// primitive. The trajectory never comes closer than the start.
TEST(ScenarioTest, StartInsideTheSafetyDistanceGetsAway) {
  PrimitiveField world(Eigen::AlignedBox3d(Eigen::Vector3d(-3, -4, 0), Eigen::Vector3d(12, 4, 3.5)));
  world.add_box({Eigen::Vector3d(-1, 0.45, 0), Eigen::Vector3d(3, 1.5, 5)});
  const Planner planner = MakePlanner();
  const PlanResult r = planner.Plan(GroundStart(0, 0, 0), GroundGoal(8, 0, 0), &world);
  Print("start inside d_s", r);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_TRUE(r.attempt_reasons.empty()) << r.attempt_reasons.front();
  EXPECT_GE(r.verify.min_clearance_m, 0.45 - 0.01);
}

// Escape (PlannerLimits::escape_min_clearance_m = 0.2 m): a start 0.25 m from a pillar, closer than
// the radius, is planned from, and until the trajectory is clear by the radius its clearance does
// not fall below the start's (less kEscapeToleranceM, 1 cm); a start at 0.15 m is refused.
TEST(ScenarioTest, StartCloserThanTheRadiusEscapesWithoutClosingIn) {
  const double radius = 0.5;
  PrimitiveField world(Eigen::AlignedBox3d(Eigen::Vector3d(-3, -4, 0), Eigen::Vector3d(12, 4, 3.5)));
  world.add_cylinder({Eigen::Vector2d(0.0, 0.25 + radius), radius, 0.0, 5.0});
  const Planner planner = MakePlanner();
  const PlanResult r = planner.Plan(GroundStart(0, 0, 0), GroundGoal(8, 0, 0), &world);
  Print("escape", r);
  ASSERT_TRUE(r.ok()) << r.message;
  const model::Trajectory& traj = *r.trajectory;
  const double ground_z = model::VehicleParams().contact_height_m();
  bool clear = false;
  double least_before_clear = 1e9;
  for (double t = 0.0; t <= traj.duration_s() && !clear; t += 0.005) {
    Eigen::Vector3d d[5];
    traj.flat_derivatives(t, d);
    // Analytic clearance of the body centre (on the ground plane) from the pillar's axis.
    const double c = std::hypot(d[0].x(), d[0].y() - (0.25 + radius)) - radius;
    least_before_clear = std::min(least_before_clear, c);
    clear = c >= PlannerLimits().vehicle_radius_m;
    EXPECT_NEAR(d[0].z(), ground_z, 0.05);
  }
  EXPECT_TRUE(clear);
  EXPECT_GE(least_before_clear, 0.25 - 0.011);
  EXPECT_GT(r.verify.min_clearance_m, 0.25 - 0.011);

  const PlanResult too_near = planner.Plan(GroundStart(0, 0.1, 0), GroundGoal(8, 0, 0), &world);
  EXPECT_EQ(too_near.status, PlanStatus::kInvalidInput);
  EXPECT_NE(too_near.message.find("start_in_collision"), std::string::npos) << too_near.message;
}

// The goal is 3 m behind the vehicle, facing the other way: a U-turn, forward all the time.
TEST(ScenarioTest, GoalBehindTurnsWithoutLateralMotion) {
  const PrimitiveField world = open_world();
  const PlannerLimits limits;
  const Planner planner = MakePlanner(limits);
  const PlanResult r = planner.Plan(GroundStart(0, 0, 0), GroundGoal(-3, 0, kPi), &world);
  Print("goal behind", r);
  ASSERT_TRUE(r.ok()) << r.message;
  const model::Trajectory& traj = *r.trajectory;
  for (const auto& piece : traj.pieces()) {
    EXPECT_EQ(piece.mode, Mode::kTerrestrial);
    EXPECT_EQ(piece.direction, 1);
  }
  EXPECT_LE(r.verify.max_heading_rate_radps, 1.05 * limits.max_heading_rate_radps);
  EXPECT_LE(r.verify.max_heading_accel_radps2, 1.05 * limits.max_heading_accel_radps2);
  // No lateral motion: in the reference, the velocity is along the body x axis and forward.
  double max_lateral = 0.0;
  for (double t = 0.0; t <= traj.duration_s(); t += 0.01) {
    const model::TrajectorySample s = traj.evaluate(t);
    const Eigen::Vector3d v = s.ref.x.segment<3>(model::kVel);
    Eigen::Vector3d d[5];
    traj.flat_derivatives(t, d);
    const Eigen::Vector3d v_poly(d[1].x(), d[1].y(), 0.0);
    const Eigen::Vector3d y_B = s.ref.R_WB.col(1);
    max_lateral = std::max(max_lateral, std::abs(v_poly.dot(y_B)));
    if (v_poly.norm() > 0.05) {
      EXPECT_GT(v_poly.dot(s.ref.R_WB.col(0)), 0.0) << "backwards at t = " << t;
    }
    (void)v;
  }
  EXPECT_LT(max_lateral, 0.05);  // m/s; what remains is the slow start and stop below the heading threshold
  Eigen::Vector3d d[5];
  traj.flat_derivatives(traj.duration_s(), d);
  EXPECT_NEAR(d[0].x(), -3.0, 1e-6);
  const model::TrajectorySample end = traj.evaluate(traj.duration_s());
  EXPECT_NEAR(std::cos(end.ref.psi_rad - kPi), 1.0, 1.0 - std::cos(0.2));
}

// With reversing allowed, a goal straight behind with the same heading is reached backwards.
TEST(ScenarioTest, ReversingWhenAllowed) {
  const PrimitiveField world = open_world();
  PlannerLimits limits;
  limits.allow_reverse = true;
  const Planner planner = MakePlanner(limits);
  const PlanResult r = planner.Plan(GroundStart(0, 0, 0), GroundGoal(-3, 0, 0), &world);
  Print("reverse", r);
  ASSERT_TRUE(r.ok()) << r.message;
  bool backwards = false;
  for (const auto& piece : r.trajectory->pieces()) backwards |= piece.direction == -1;
  EXPECT_TRUE(backwards);
  const model::TrajectorySample end = r.trajectory->evaluate(r.trajectory->duration_s());
  EXPECT_NEAR(std::cos(end.ref.psi_rad), 1.0, 1.0 - std::cos(0.2));
}

// Reversing is off by default: the same goal is reached forwards.
TEST(ScenarioTest, NoReversingByDefault) {
  const PrimitiveField world = open_world();
  const Planner planner = MakePlanner();
  const PlanResult r = planner.Plan(GroundStart(0, 0, 0), GroundGoal(-3, 0, 0), &world);
  Print("no reverse", r);
  ASSERT_TRUE(r.ok()) << r.message;
  for (const auto& piece : r.trajectory->pieces()) EXPECT_EQ(piece.direction, 1);
}

}  // namespace
}  // namespace tabv::planner

namespace tabv::planner {
namespace {

// From a hover to a terrestrial goal beyond the fence: the first piece is aerial, it lands and arrives.
TEST(ScenarioTest, AerialStartLandsAtATerrestrialGoal) {
  const PrimitiveField world = fence_world();
  const Planner planner = MakePlanner();
  StartState start;
  start.mode = Mode::kAerial;
  start.p_W = Eigen::Vector3d(4.0, 0.0, 2.0);  // hovering before the fence
  Goal goal = GroundGoal(9.0, 0.0, 0.0);
  const PlanResult r = planner.Plan(start, goal, &world);
  Print("aerial start", r);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.trajectory->pieces().front().mode, Mode::kAerial);
  EXPECT_EQ(r.trajectory->pieces().back().mode, Mode::kTerrestrial);
  Eigen::Vector3d d[5];
  r.trajectory->flat_derivatives(0.0, d);
  EXPECT_NEAR((d[0] - start.p_W).norm(), 0.0, 1e-9);
  EXPECT_NEAR(d[1].norm(), 0.0, 1e-9);
}

// A hover a millimetre above the flight band's top (3 m; the height control's error) is planned
// from, the trajectory starting where the vehicle is; 0.5 m above (beyond start_band_tolerance_m,
// 0.2 m) is refused.
TEST(ScenarioTest, AerialStartJustAboveTheBandIsPlannedFrom) {
  const PrimitiveField world = open_world();
  const Planner planner = MakePlanner();
  StartState start;
  start.mode = Mode::kAerial;
  start.p_W = Eigen::Vector3d(0.0, 0.0, PlannerLimits().max_flight_height_m + 0.001);
  const PlanResult r = planner.Plan(start, GroundGoal(5.0, 0.0, 0.0), &world);
  Print("above the band", r);
  ASSERT_TRUE(r.ok()) << r.message;
  Eigen::Vector3d d[5];
  r.trajectory->flat_derivatives(0.0, d);
  EXPECT_NEAR((d[0] - start.p_W).norm(), 0.0, 1e-9);

  start.p_W.z() = PlannerLimits().max_flight_height_m + 0.5;
  const PlanResult far = planner.Plan(start, GroundGoal(5.0, 0.0, 0.0), &world);
  EXPECT_EQ(far.status, PlanStatus::kInvalidInput);
  EXPECT_NE(far.message.find("start_outside_map"), std::string::npos) << far.message;
}

// From the ground to a hover point: it takes off and ends in the air at rest.
TEST(ScenarioTest, TakeoffToAnAerialGoal) {
  const PrimitiveField world = open_world();
  const Planner planner = MakePlanner();
  Goal goal;
  goal.p_W = Eigen::Vector3d(3.0, 0.0, 1.5);
  goal.mode = GoalMode::kAerial;
  const PlanResult r = planner.Plan(GroundStart(0, 0, 0), goal, &world);
  Print("aerial goal", r);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.trajectory->pieces().back().mode, Mode::kAerial);
  Eigen::Vector3d d[5];
  r.trajectory->flat_derivatives(r.trajectory->duration_s(), d);
  EXPECT_NEAR((d[0] - goal.p_W).norm(), 0.0, 1e-6);
  EXPECT_NEAR(d[1].norm(), 0.0, 1e-6);
}

// A path with a cusp (forward, stop, backward) is refined as two stretches between rest states.
TEST(RefinerProblemsTest, CuspSplitsIntoStretchesWithRestEnds) {
  std::vector<PathPoint> path(5);
  const double xs[5] = {0.0, 0.5, 1.0, 0.6, 0.2};
  const int dirs[5] = {1, 1, 1, -1, -1};
  for (int k = 0; k < 5; ++k) {
    path[static_cast<std::size_t>(k)].p_W = Eigen::Vector3d(xs[k], 0.0, 0.12);
    path[static_cast<std::size_t>(k)].direction = dirs[k];
    path[static_cast<std::size_t>(k)].duration_s = k == 0 ? 0.0 : 0.5;
  }
  StartState start = GroundStart(0, 0, 0);
  Goal goal = GroundGoal(0.2, 0, 0);
  const std::vector<RefinerProblem> problems = make_refiner_problems(path, start, goal, 0.12, 1.0, 1.0);
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_EQ(problems[0].durations.size(), 2);
  EXPECT_EQ(problems[1].durations.size(), 2);
  // The cusp at x = 1: the first stretch arrives at rest decelerating forwards (a along -x) ...
  EXPECT_NEAR(problems[0].tail(0, 0), 1.0, 1e-12);
  EXPECT_NEAR(problems[0].tail.col(1).norm(), 0.0, 1e-12);
  EXPECT_LT(problems[0].tail(0, 2), 0.0);
  // ... and the second leaves it at rest accelerating backwards (also along -x), to the goal.
  EXPECT_NEAR(problems[1].head(0, 0), 1.0, 1e-12);
  EXPECT_NEAR(problems[1].head.col(1).norm(), 0.0, 1e-12);
  EXPECT_LT(problems[1].head(0, 2), 0.0);
  EXPECT_NEAR(problems[1].tail(0, 0), 0.2, 1e-12);
  EXPECT_GT(problems[1].tail(0, 2), 0.0);  // decelerating a backward motion
  for (int eta : problems[1].directions) EXPECT_EQ(eta, -1);
}

// Merged pieces: runs of one mode are split into about primitives_per_piece primitives each, never
// across a mode change; the durations add up and each piece ends on its last primitive's end.
TEST(RefinerProblemsTest, PrimitivesOfOneModeMergeIntoPieces) {
  // 4 driven primitives, 3 flown (the last a landing), 2 driven.
  const Mode piece_modes[10] = {Mode::kTerrestrial, Mode::kTerrestrial, Mode::kTerrestrial, Mode::kTerrestrial,
                                Mode::kTerrestrial, Mode::kAerial,      Mode::kAerial,      Mode::kAerial,
                                Mode::kTerrestrial, Mode::kTerrestrial};
  std::vector<PathPoint> path(10);
  for (int k = 0; k < 10; ++k) {
    PathPoint& pt = path[static_cast<std::size_t>(k)];
    pt.p_W = Eigen::Vector3d(0.5 * k, 0.1 * k, (k >= 5 && k <= 6) ? 1.0 : 0.12);
    pt.piece_mode = piece_modes[k];
    pt.mode = (k >= 5 && k <= 6) ? Mode::kAerial : Mode::kTerrestrial;
    pt.duration_s = k == 0 ? 0.0 : 0.4 + 0.01 * k;
  }
  const std::vector<RefinerProblem> problems =
      make_refiner_problems(path, GroundStart(0, 0, 0), GroundGoal(4.5, 0.9, 0), 0.12, 1.0, 1.0, 3);
  ASSERT_EQ(problems.size(), 1u);
  const RefinerProblem& pb = problems[0];
  // Path indices where the pieces end: 2, 4 (the run of 4 as 2 + 2), 7 (the flight), 9.
  const int ends[4] = {2, 4, 7, 9};
  ASSERT_EQ(pb.durations.size(), 4);
  ASSERT_EQ(pb.waypoints.cols(), 3);
  const Mode modes[4] = {Mode::kTerrestrial, Mode::kTerrestrial, Mode::kAerial, Mode::kTerrestrial};
  int begin = 0;
  for (int i = 0; i < 4; ++i) {
    double duration = 0.0;
    for (int k = begin + 1; k <= ends[i]; ++k) duration += path[static_cast<std::size_t>(k)].duration_s;
    begin = ends[i];
    EXPECT_NEAR(pb.durations[i], duration, 1e-12) << "piece " << i;
    EXPECT_EQ(pb.modes[static_cast<std::size_t>(i)], modes[i]) << "piece " << i;
    if (i < 3) {
      EXPECT_NEAR((pb.waypoints.col(i) - path[static_cast<std::size_t>(ends[i])].p_W).norm(), 0.0, 1e-12)
          << "piece " << i;
    }
  }
  // One primitive per piece: the path as it is.
  EXPECT_EQ(
      make_refiner_problems(path, GroundStart(0, 0, 0), GroundGoal(4.5, 0.9, 0), 0.12, 1.0, 1.0, 1)[0].durations.size(),
      9);
}

}  // namespace
}  // namespace tabv::planner
