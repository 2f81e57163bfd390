#pragma once
/// MJCF (MuJoCo XML) model of the vehicle, built from VehicleParams and SimParams.
///
/// Bodies and frames:
///  - `base`: free joint; its frame is the body frame B (x forward, y left along the axle, z along
///    thrust) with origin at the nominal centre of mass. The true centre of mass is at
///    PlantMismatch::com_offset_B_m. Collides as a frame box and four rotor discs.
///  - `wheel_left` (+y) and `wheel_right` (-y): passive wheels on hinge joints along y_B at
///    (0, +-track/2, -axle_offset_z). They collide as spheres of the wheel radius (a sphere
///    touches flat ground at the same point as a disc wheel, and has a smooth single-point contact),
///    so the nonholonomic constraint comes from wheel-ground friction, not from a constraint.
///  - Four site actuators `rotor1..4` at VehicleParams::rotor_position_B(i) applying thrust along
///    z_B and the reaction torque rotor_yaw_sign(i) * c_m / c_t * thrust about z_B (paper eq. 3);
///    ctrl = the rotor thrust after the motor dynamics (done by the Simulator).
///  - World: the ground plane and a pool of obstacle proxy geoms (boxes and cylinders) that the
///    Simulator moves onto the obstacles near the vehicle.
/// The masses and inertias are chosen so that the whole vehicle (base + wheels) has exactly the
/// true mass and centre of mass, and the true inertia about it as the rotors see it in flight:
/// the wheels spin freely about the axle, so their spin inertia (1/2 m_w r^2 each) is not part of
/// VehicleParams::inertia_diag_kgm2 (it shows on the ground, as rolling inertia).
#include <Eigen/Core>

#include <string>

#include "tabv/model/vehicle_params.hpp"
#include "tabv/sim/sim_params.hpp"

namespace tabv::sim {

/// Mass properties of one rigid body: mass, centre of mass and inertia about it, in B.
struct MassProperties {
  double mass_kg = 0.0;
  Eigen::Vector3d com_B_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia_kgm2 = Eigen::Matrix3d::Zero();
};

/// The base body's mass properties that make base + two wheels match the true vehicle
/// (nominal params with sim.mismatch applied). Throws std::invalid_argument naming the field if
/// the wheels are too heavy for that (non-positive base mass or an impossible base inertia).
MassProperties base_mass_properties(const model::VehicleParams& vehicle, const SimParams& sim);

/// Mass properties of one wheel (a uniform disc of wheel_mass_kg and wheel radius) about its centre.
MassProperties wheel_mass_properties(const model::VehicleParams& vehicle, const SimParams& sim);

/// Position of the left (+1) or right (-1) wheel centre in B.
Eigen::Vector3d wheel_position_B(const model::VehicleParams& vehicle, int side);

/// The MJCF text with box_proxies / cylinder_proxies obstacle geoms parked out of the way.
std::string build_mjcf(const model::VehicleParams& vehicle, const SimParams& sim, int box_proxies,
                       int cylinder_proxies);

}  // namespace tabv::sim
