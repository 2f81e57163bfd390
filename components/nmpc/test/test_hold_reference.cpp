// HoldReference: the pose the NMPC holds before the first trajectory, against closed forms.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "tabv/model/flatness.hpp"
#include "tabv/model/vehicle_params.hpp"
#include "tabv/nmpc/hold_reference.hpp"

namespace tabv {
namespace nmpc {
namespace {

StateEstimate estimate_at(const Eigen::Vector3d& p, const Eigen::Quaterniond& q, model::Mode mode) {
  StateEstimate e;
  e.x.setZero();
  e.x.segment<3>(model::kPos) = p;
  e.x.segment<4>(model::kQuat) << q.w(), q.x(), q.y(), q.z();
  e.x.segment<3>(model::kVel) << 0.3, -0.2, 0.1;  // the hold ignores the measured motion
  e.mode = mode;
  return e;
}

// ZYX Euler angles: q = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Quaterniond zyx(double yaw, double pitch, double roll) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
}

TEST(HoldReference, HeadingOfAQuaternionIsTheZyxYaw) {
  for (double yaw : {-3.0, -1.2, 0.0, 0.4, 2.9}) {
    for (double pitch : {-0.4, 0.0, 0.3}) {
      const Eigen::Quaterniond q = zyx(yaw, pitch, 0.2);
      EXPECT_NEAR(model::yaw_rad_of_quaternion(q.w(), q.x(), q.y(), q.z()), yaw, 1e-12) << yaw << " " << pitch;
    }
  }
}

TEST(HoldReference, OnTheGroundStandsLevelAtTheContactHeightWithTheGroundThrust) {
  const model::VehicleParams vehicle;
  model::FlatnessParams params;
  params.terrestrial_thrust_N = 3.0;
  const model::FlatnessMap flatness(vehicle, params);
  const double yaw = 0.7;
  const HoldReference hold(flatness, estimate_at({1.0, -2.0, 0.3}, zyx(yaw, 0.15, 0.0), model::Mode::kTerrestrial));
  ReferencePoint r;
  hold.Evaluate(123.0, &r);
  EXPECT_EQ(r.mode, model::Mode::kTerrestrial);
  EXPECT_NEAR(r.x(0), 1.0, 1e-12);
  EXPECT_NEAR(r.x(1), -2.0, 1e-12);
  EXPECT_NEAR(r.x(2), vehicle.contact_height_m(), 1e-12);  // on the wheels, not the estimate's z
  const Eigen::Quaterniond q_ref(r.x(3), r.x(4), r.x(5), r.x(6));
  EXPECT_LT(q_ref.angularDistance(zyx(yaw, 0.0, 0.0)), 1e-9);  // level, same heading
  EXPECT_LT(r.x.segment<6>(model::kVel).norm(), 1e-12);        // at rest
  EXPECT_NEAR(r.u(0), 3.0, 1e-12);                             // T_c of Sec. III-B
  EXPECT_LT(r.u.tail<3>().norm(), 1e-12);
}

TEST(HoldReference, InTheAirHoversLevelWithTheWeight) {
  const model::VehicleParams vehicle;
  const model::FlatnessMap flatness(vehicle);
  const HoldReference hold(flatness, estimate_at({0.5, 0.5, 1.2}, zyx(-2.0, 0.1, -0.1), model::Mode::kAerial));
  const ReferencePoint& r = hold.point();
  EXPECT_EQ(r.mode, model::Mode::kAerial);
  EXPECT_LT((r.x.head<3>() - Eigen::Vector3d(0.5, 0.5, 1.2)).norm(), 1e-12);
  const Eigen::Quaterniond q_ref(r.x(3), r.x(4), r.x(5), r.x(6));
  EXPECT_LT(q_ref.angularDistance(zyx(-2.0, 0.0, 0.0)), 1e-9);
  EXPECT_NEAR(r.u(0), vehicle.mass_kg * vehicle.gravity_mps2, 1e-9);
  EXPECT_LT(r.u.tail<3>().norm(), 1e-12);
}

TEST(HoldReference, RejectsAnUnusableEstimate) {
  const model::FlatnessMap flatness{model::VehicleParams{}};
  StateEstimate e = estimate_at({0, 0, 0}, Eigen::Quaterniond::Identity(), model::Mode::kTerrestrial);
  e.x(0) = std::nan("");
  EXPECT_THROW(HoldReference(flatness, e), std::invalid_argument);
  e = estimate_at({0, 0, 0}, Eigen::Quaterniond::Identity(), model::Mode::kTerrestrial);
  e.x.segment<4>(model::kQuat).setZero();
  EXPECT_THROW(HoldReference(flatness, e), std::invalid_argument);
}

// stop_trajectory against its closed form: from v0 to rest in T = 1.5 |v0| / a_max with the peak
// deceleration a_max at T / 2, zero acceleration at both ends, the stop at p0 + v0 T / 2.
TEST(StopTrajectory, BrakesFromTheMeasuredVelocityWithThePeakDeceleration) {
  const model::VehicleParams vehicle;
  const model::FlatnessParams flatness;
  for (const bool ground : {true, false}) {
    const double yaw = 0.6;
    StateEstimate e = estimate_at({1.0, 2.0, ground ? 0.3 : 1.5}, zyx(yaw, 0.0, 0.0),
                                  ground ? model::Mode::kTerrestrial : model::Mode::kAerial);
    const Eigen::Vector3d heading(std::cos(yaw), std::sin(yaw), 0.0);
    const Eigen::Vector3d lateral(-std::sin(yaw), std::cos(yaw), 0.0);
    // On the ground the lateral part is slip and is not "stopped" by the reference.
    e.x.segment<3>(model::kVel) = 1.2 * heading + (ground ? 0.1 * lateral : Eigen::Vector3d(0.0, 0.3, -0.2));
    const Eigen::Vector3d v0 = ground ? Eigen::Vector3d(1.2 * heading) : Eigen::Vector3d(e.x.segment<3>(model::kVel));
    const auto stop = stop_trajectory(e, vehicle, flatness, 1.0);
    const double T = 1.5 * v0.norm() / 1.0;
    ASSERT_NEAR(stop->duration_s(), T, 1e-12);
    double peak = 0.0;
    for (int i = 0; i <= 200; ++i) {
      const model::TrajectorySample s = stop->evaluate(T * i / 200.0);
      peak = std::max(peak, s.flat.a_W.norm());
      EXPECT_EQ(s.mode, ground ? model::Mode::kTerrestrial : model::Mode::kAerial);
    }
    EXPECT_NEAR(peak, 1.0, 1e-3);  // sampled at T/2 exactly (i = 100)
    const model::TrajectorySample start = stop->evaluate(0.0), end = stop->evaluate(T);
    EXPECT_LT((start.flat.v_W - v0).norm(), 1e-12);
    EXPECT_LT(start.flat.a_W.norm(), 1e-12);
    EXPECT_LT(end.flat.v_W.norm(), 1e-12);
    EXPECT_LT(end.flat.a_W.norm(), 1e-12);
    Eigen::Vector3d p_end = Eigen::Vector3d(1.0, 2.0, ground ? vehicle.contact_height_m() : 1.5) + 0.5 * T * v0;
    EXPECT_LT((end.flat.p_W - p_end).norm(), 1e-9) << (ground ? "ground" : "air");
  }
  // Rolling backwards: eta = -1, the heading stays.
  StateEstimate back = estimate_at({0, 0, 0.3}, zyx(0.2, 0.0, 0.0), model::Mode::kTerrestrial);
  back.x.segment<3>(model::kVel) = -0.8 * Eigen::Vector3d(std::cos(0.2), std::sin(0.2), 0.0);
  EXPECT_EQ(stop_trajectory(back, vehicle, flatness, 1.0)->pieces()[0].direction, -1);
  EXPECT_THROW(stop_trajectory(back, vehicle, flatness, 0.0), std::invalid_argument);
}

// From rest the stop lasts min_duration_s and stays put; a sinking stop in the air ends above the floor.
TEST(StopTrajectory, FromRestHoldsAndASinkingStopEndsAboveTheFloor) {
  const model::VehicleParams vehicle;
  const model::FlatnessParams flatness;
  StateEstimate rest = estimate_at({1.0, 1.0, 0.8}, zyx(0.3, 0.0, 0.0), model::Mode::kAerial);
  rest.x.segment<3>(model::kVel).setZero();
  const auto hold = stop_trajectory(rest, vehicle, flatness, 1.0, 0.2);
  EXPECT_NEAR(hold->duration_s(), 0.2, 1e-12);
  EXPECT_LT((hold->evaluate(0.2).flat.p_W - Eigen::Vector3d(1.0, 1.0, 0.8)).norm(), 1e-12);
  StateEstimate sink = estimate_at({0.0, 0.0, 0.4}, zyx(0.0, 0.0, 0.0), model::Mode::kAerial);
  sink.x.segment<3>(model::kVel) << 0.8, 0.0, -0.6;  // |v0| = 1: T = 1.5 s would sink 0.45 m
  const auto stop = stop_trajectory(sink, vehicle, flatness, 1.0);
  const double floor_m = vehicle.contact_height_m() + 0.05;
  EXPECT_NEAR(stop->duration_s(), 2.0 * (0.4 - floor_m) / 0.6, 1e-12);
  double lowest = 1e9;
  for (int i = 0; i <= 100; ++i) lowest = std::min(lowest, stop->evaluate(stop->duration_s() * i / 100.0).flat.p_W.z());
  EXPECT_NEAR(lowest, floor_m, 1e-9);
}

}  // namespace
}  // namespace nmpc
}  // namespace tabv
