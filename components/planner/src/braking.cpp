// Stopping trajectory (see braking.hpp).
#include "tabv/planner/braking.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "tabv/planner/distance_field.hpp"

namespace tabv::planner {
namespace {

// Quintic p(t) on [0, T] with p, p', p'' given at both ends (the closed form of the s = 3 MINCO
// piece with one segment).
void Quintic(const Eigen::Vector3d& p0, const Eigen::Vector3d& v0, const Eigen::Vector3d& a0, const Eigen::Vector3d& p1,
             const Eigen::Vector3d& v1, const Eigen::Vector3d& a1, double T, std::array<Eigen::Vector3d, 6>* c) {
  const double T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
  (*c)[0] = p0;
  (*c)[1] = v0;
  (*c)[2] = 0.5 * a0;
  (*c)[3] = (20.0 * (p1 - p0) - (8.0 * v1 + 12.0 * v0) * T - (3.0 * a0 - a1) * T2) / (2.0 * T3);
  (*c)[4] = (30.0 * (p0 - p1) + (14.0 * v1 + 16.0 * v0) * T + (3.0 * a0 - 2.0 * a1) * T2) / (2.0 * T4);
  (*c)[5] = (12.0 * (p1 - p0) - 6.0 * (v1 + v0) * T - (a0 - a1) * T2) / (2.0 * T5);
}

// The largest ratio of a kinematic figure to its limit (speed, acceleration, heading rate and
// acceleration): how far beyond the limits a stop goes. The other checks of verify() (thrust,
// normal force, height) are not ranked: a stop does not change them much, and one failing only
// them ranks by its kinematics like any other.
double WorstLimitRatio(const VerifyReport& r, const PlannerLimits& limits) {
  return std::max({r.max_speed_mps / limits.max_speed_mps, r.max_accel_mps2 / limits.max_accel_mps2,
                   r.max_heading_rate_radps / limits.max_heading_rate_radps,
                   r.max_heading_accel_radps2 / limits.max_heading_accel_radps2});
}

}  // namespace

BrakingResult braking_trajectory(const StartState& start, const PlannerLimits& limits, double rest_accel_mps2,
                                 const model::VehicleParams& vehicle, const VerifyParams& verify_params) {
  BrakingResult out;
  const bool ground = start.mode == Mode::kTerrestrial;
  Eigen::Vector3d v0 = start.v_W, a0 = start.a_W;
  const Eigen::Vector3d heading(std::cos(start.heading_rad), std::sin(start.heading_rad), 0.0);
  int eta = 1;
  if (ground) {
    v0.z() = 0.0;
    a0.z() = 0.0;
    eta = heading.dot(v0) < 0.0 ? -1 : 1;
  }
  const Eigen::Vector3d a1 = ground ? Eigen::Vector3d(-eta * rest_accel_mps2 * heading) : Eigen::Vector3d::Zero();
  // Free space around the stop, for the dynamic checks of verify() only.
  const double reach = v0.norm() * 20.0 + 10.0;
  const PrimitiveField free_space(
      Eigen::AlignedBox3d(start.p_W - Eigen::Vector3d::Constant(reach), start.p_W + Eigen::Vector3d::Constant(reach)));
  PlannerLimits check_limits = limits;
  check_limits.max_flight_height_m = 1e3;
  const double ground_body_height = ground ? start.p_W.z() : limits.ground_height_m + vehicle.contact_height_m();
  // The quintic's peak deceleration is 1.5 |v0| / T at T / 2 (a0 = a1 = 0): T = 1.5 |v0| / a_max is
  // the shortest that keeps a_max; a start acceleration or the terrestrial rest acceleration may
  // need a longer one (1.2x per attempt).
  double T = std::max(0.5, 1.5 * v0.norm() / limits.max_accel_mps2);
  BrakingResult closest;  // of the ones beyond a limit, the least far beyond
  double closest_ratio = std::numeric_limits<double>::infinity();
  for (int attempt = 0; attempt < 10; ++attempt, T *= 1.2) {
    model::TrajectoryPiece piece;
    piece.duration_s = T;
    piece.mode = start.mode;
    piece.direction = eta;
    // The stop point at the distance of a linear slow-down; in flight within the band (a stop
    // while descending would otherwise end below the ground, one while climbing above the band).
    Eigen::Vector3d p1 = start.p_W + 0.5 * T * v0;
    if (!ground) p1.z() = std::clamp(p1.z(), ground_body_height, limits.ground_height_m + limits.max_flight_height_m);
    Quintic(start.p_W, v0, a0, p1, Eigen::Vector3d::Zero(), a1, T, &piece.coeffs);
    auto trajectory = std::make_shared<const model::Trajectory>(
        std::vector<model::TrajectoryPiece>{piece}, model::YawPolicy::kAlongVelocity, start.heading_rad, vehicle);
    out.verify = verify(*trajectory, free_space, check_limits, ground_body_height, verify_params);
    out.duration_s = T;
    out.trajectory = std::move(trajectory);
    out.within_limits = out.verify.ok;
    if (out.within_limits) {
      out.worst_limit_ratio = WorstLimitRatio(out.verify, limits);
      return out;
    }
    const double ratio = WorstLimitRatio(out.verify, limits);
    out.worst_limit_ratio = ratio;
    if (!closest.trajectory || ratio < closest_ratio) {  // the first one whatever its ratio (NaN)
      closest_ratio = ratio;
      closest = out;
    }
  }
  return closest;  // beyond a limit, but still a stop
}

}  // namespace tabv::planner
