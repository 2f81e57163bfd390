#pragma once
/// @file
/// Reference trajectories for the closed-loop tests and the benchmark, built as the planner would
/// send them: degree-5 polynomial pieces with a mode each (model::Trajectory), here quintic Hermite
/// fits of analytic curves (position, velocity and acceleration match at every knot).

#include <functional>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "tabv/model/trajectory.hpp"
#include "tabv/model/vehicle_params.hpp"

namespace tabv {
namespace nmpc {

/// Position, velocity and acceleration of an analytic curve at one time.
struct CurvePoint {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
};

/// Quintic Hermite pieces of length piece_s over [0, duration_s] matching curve(t) (p, v, a) at the
/// knots; the mode of each piece is mode(t) at its midpoint.
std::vector<model::TrajectoryPiece> FitPieces(const std::function<CurvePoint(double)>& curve, double duration_s,
                                              double piece_s, const std::function<model::Mode(double)>& mode);

/// Lemniscate of Gerono x = a sin(th), y = a/2 sin(2 th) with th(t) ramped up smoothly from rest.
struct LemniscateOptions {
  double max_speed_mps = 2.0;   ///< speed at the crossing (paper: 2.0 m/s)
  double max_accel_mps2 = 1.8;  ///< largest acceleration at full speed (paper: 1.8 m/s^2)
  double duration_s = 20.0;
  double ramp_s = 2.0;    ///< smooth start from rest
  double height_m = 1.5;  ///< aerial flight height (terrestrial: contact height)
  double piece_s = 0.2;
};

/// The analytic lemniscate (for checking the fit).
CurvePoint LemniscatePoint(const LemniscateOptions& options, double z_m, double t_s);

/// Lemniscate trajectory, aerial at height_m or terrestrial at the contact height, yaw along velocity.
std::shared_ptr<const model::Trajectory> MakeLemniscate(const LemniscateOptions& options, model::Mode mode,
                                                        const model::VehicleParams& vehicle);

/// Drive along x (accelerate to cruise_mps), take off at takeoff_s, fly a smooth hop of hop_height_m,
/// land at landing_s, drive on and stop. Heading constant (+x).
struct HopOptions {
  double cruise_mps = 1.0;
  double takeoff_s = 3.0;
  double landing_s = 7.0;
  double hop_height_m = 1.0;
  double duration_s = 12.0;
  double piece_s = 0.2;
};
std::shared_ptr<const model::Trajectory> MakeTakeoffLanding(const HopOptions& options,
                                                            const model::VehicleParams& vehicle);

/// Hover at p_W (aerial) with constant yaw: a trajectory that never moves.
std::shared_ptr<const model::Trajectory> MakeHover(const Eigen::Vector3d& p_W, double yaw_rad, double duration_s,
                                                   const model::VehicleParams& vehicle);

}  // namespace nmpc
}  // namespace tabv
