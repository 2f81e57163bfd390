// verify() on hand-made trajectories with closed-form peaks (minimum-jerk rest-to-rest profile:
// peak speed 1.875 D / T, peak acceleration 5.7735 D / T^2).
#include "tabv/planner/verify.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "tabv/planner/scenarios.hpp"

namespace tabv::planner {
namespace {

// p(t) = p0 + D (10 s^3 - 15 s^4 + 6 s^5) e, s = t / T.
model::TrajectoryPiece MinimumJerkPiece(const Eigen::Vector3d& p0, const Eigen::Vector3d& delta, double T,
                                        model::Mode mode) {
  model::TrajectoryPiece piece;
  piece.duration_s = T;
  piece.mode = mode;
  piece.coeffs[0] = p0;
  piece.coeffs[3] = 10.0 * delta / std::pow(T, 3);
  piece.coeffs[4] = -15.0 * delta / std::pow(T, 4);
  piece.coeffs[5] = 6.0 * delta / std::pow(T, 5);
  return piece;
}

constexpr double kGroundZ = 0.12;  // ground 0 + wheel radius

model::Trajectory Make(const model::TrajectoryPiece& piece) {
  return model::Trajectory({piece}, model::YawPolicy::kAlongVelocity, 0.0, model::VehicleParams());
}

TEST(VerifyTest, FeasibleDriveAndClosedFormPeaks) {
  const PrimitiveField world = open_world();
  const auto traj = Make(
      MinimumJerkPiece(Eigen::Vector3d(-3, 0, kGroundZ), Eigen::Vector3d(6, 0, 0), 6.0, model::Mode::kTerrestrial));
  const VerifyReport r = verify(traj, world, PlannerLimits(), kGroundZ);
  EXPECT_TRUE(r.ok) << r.reason;
  EXPECT_NEAR(r.max_speed_mps, 1.875 * 6.0 / 6.0, 1e-3);
  EXPECT_NEAR(r.max_accel_mps2, 5.7735 * 6.0 / 36.0, 2e-3);
  EXPECT_NEAR(r.max_heading_rate_radps, 0.0, 1e-9);
  EXPECT_NEAR(r.length_m, 6.0, 1e-6);
  EXPECT_EQ(r.flight_time_s, 0.0);
  EXPECT_GT(r.min_normal_force_N, 0.0);
}

TEST(VerifyTest, TooFast) {
  const PrimitiveField world = open_world();
  const auto traj = Make(
      MinimumJerkPiece(Eigen::Vector3d(-3, 0, kGroundZ), Eigen::Vector3d(6, 0, 0), 3.0, model::Mode::kTerrestrial));
  PlannerLimits limits;
  limits.max_accel_mps2 = 4.0;  // peak 3.85 m/s^2: only the speed is violated
  const VerifyReport r = verify(traj, world, limits, kGroundZ);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.reason.find("speed"), std::string::npos) << r.reason;
  EXPECT_NEAR(r.max_speed_mps, 1.875 * 2.0, 1e-3);
}

TEST(VerifyTest, OffTheGround) {
  const PrimitiveField world = open_world();
  const auto traj = Make(MinimumJerkPiece(Eigen::Vector3d(-3, 0, kGroundZ + 0.2), Eigen::Vector3d(6, 0, 0), 6.0,
                                          model::Mode::kTerrestrial));
  const VerifyReport r = verify(traj, world, PlannerLimits(), kGroundZ);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.reason.find("ground height"), std::string::npos) << r.reason;
}

TEST(VerifyTest, ThroughAnObstacle) {
  PrimitiveField world = open_world();
  world.add_cylinder({Eigen::Vector2d(0, 0), 0.3, 0.0, 2.0});
  const auto traj = Make(
      MinimumJerkPiece(Eigen::Vector3d(-3, 0, kGroundZ), Eigen::Vector3d(6, 0, 0), 6.0, model::Mode::kTerrestrial));
  const VerifyReport r = verify(traj, world, PlannerLimits(), kGroundZ);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.reason.find("clearance"), std::string::npos) << r.reason;
  EXPECT_LT(r.min_clearance_m, 0.0);
}

// The flight band's top is ground_height_m + max_flight_height_m = 3 m (+ 0.1 m tolerance): a climb
// to 3.5 m is refused where it crosses 3.1 m; a start above the band (a hover just over it) may
// descend from there.
TEST(VerifyTest, AboveTheFlightBand) {
  const PrimitiveField world = open_world();
  const auto climb =
      Make(MinimumJerkPiece(Eigen::Vector3d(0, 0, 2.0), Eigen::Vector3d(3, 0, 1.5), 6.0, model::Mode::kAerial));
  const VerifyReport r = verify(climb, world, PlannerLimits(), kGroundZ);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.reason.find("above the flight band"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("beyond 3.1"), std::string::npos) << r.reason;

  const auto descent =
      Make(MinimumJerkPiece(Eigen::Vector3d(0, 0, 3.15), Eigen::Vector3d(3, 0, -0.6), 6.0, model::Mode::kAerial));
  const VerifyReport d = verify(descent, world, PlannerLimits(), kGroundZ);
  EXPECT_TRUE(d.ok) << d.reason;
}

// Flatness: a vertical climb of 4 m in 1.2 s needs a_z = 5.77 * 4 / 1.44 = 16 m/s^2, i.e. a thrust of
// m (g + a_z) = 23.5 N > 4 x 5.13 N, even with the acceleration limit itself out of the way.
TEST(VerifyTest, ThrustBeyondTheRotors) {
  const PrimitiveField world = open_world();
  PlannerLimits limits;
  limits.max_accel_mps2 = 20.0;
  limits.max_speed_mps = 20.0;
  const auto traj =
      Make(MinimumJerkPiece(Eigen::Vector3d(0, 0, 0.5), Eigen::Vector3d(0, 0, 4.0), 1.2, model::Mode::kAerial));
  const VerifyReport r = verify(traj, world, limits, kGroundZ);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.reason.find("thrust"), std::string::npos) << r.reason;
  const model::VehicleParams vehicle;
  EXPECT_NEAR(r.max_thrust_N, vehicle.mass_kg * (vehicle.gravity_mps2 + 5.7735 * 4.0 / 1.44), 0.05);
}

}  // namespace
}  // namespace tabv::planner
