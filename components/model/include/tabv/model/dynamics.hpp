#pragma once
/// @file
/// Unified bimodal dynamics x_dot = f(x, u, mode) of paper eq. 6, its RK4 discretisation and the
/// analytic Jacobians of both.
///
/// State x = [p_W (0..2), q_WB (3..6, w x y z), v_W (7..9), w_B (10..12)], input u = [T, tau_B] (N, N m).
/// R = R(q) is the rotation B -> W written with the homogeneous quadratic formula (exact for unit q),
/// x_B = R e1, y_B = R e2, z_B = R e3, M = diag(inertia), g = gravity_mps2, e3 = z_W.
///
/// Derivation
/// ----------
/// Both modes share eqs. 1-2 with the rotor wrench (eq. 3); they differ only in the external force and
/// torque of the ground contact, which in terrestrial mode are constraint reactions solved in closed
/// form so that the constraints hold (ideal constraints: each reaction acts along the gradient of its
/// constraint with respect to the accelerations):
///   p_dot = v,   q_dot = 1/2 q o [0, w_B]                                       (eq. 6a)
///   m v_dot = T z_B - m g e3 + mu (F_n e3 + F_l y_B)                             (eqs. 1, 6a)
///   M w_dot = tau_B - w_B x M w_B + mu tau_r n_B                                 (eq. 2)
/// with mu = 0 in aerial mode and mu = 1 in terrestrial mode (the mode flag of the NMPC, mu_g).
/// Terrestrial constraints, with h_c = contact_height_m():
///   c1 = p_z - h_c = 0                 ground contact (eq. 5 / 6c)
///   c2 = v . y_B = 0                   no lateral slip (nonholonomic, eq. 4 / 6b)
///   c3 = e3 . y_B = 0                  no roll on flat ground (y_B horizontal; = cos(pitch) sin(roll))
/// Differentiating to the acceleration level (c1 twice, c2 once, c3 twice), with Baumgarte terms that
/// vanish on the constraint manifold and pull a perturbed state back to it (rate k = constraint
/// stabilization rate; k = 0 gives the pure paper model, where an off-manifold error is never corrected):
///   e3 . v_dot = b1 = -2 k v_z - k^2 c1
///   y_B . v_dot = b2 = -v . R (w_B x e2) - k c2
///   n_B . w_dot = b3 = -e3 . R (w_B x (w_B x e2)) - 2 k c3_dot - k^2 c3,
///   where c3_dot = e3 . R (w_B x e2) and n_B = e2 x R^T e3 (on the manifold the unit roll axis x_C
///   expressed in B, [cos(pitch), 0, sin(pitch)]; its norm is sqrt(1 - c3^2)). The normal force acts along e3 (the
///   gradient of c1), the lateral force along y_B
///   (= y_C, the horizontal axle direction, when the roll is zero) and the roll reaction is a pure
///   couple about n_B (the two wheels' normal forces differ; it adds no net force).
/// Solved for: with a0 = (T z_B - m g e3) / m, s = e3 . y_B (0 on the manifold):
///   [1 s; s 1] [F_n; F_l] / m = [b1 - a0_z; b2 - a0 . y_B]
///   tau_r = (b3 - n_B . w_dot0) / (n_B . M^-1 n_B),   w_dot0 = M^-1 (tau_B - w_B x M w_B).
/// On the manifold this gives F_n = m g - T z_B,z (eq. 6 with F_n = [0, 0, F_n]), F_l = m v_long psi_dot
/// (the centripetal force of the turn) and tau_r = -n_B . w_dot0 / (n_B . M^-1 n_B).
/// Lift-off: F_n turns negative when T z_B,z > m g (the ground would have to pull the vehicle down);
/// normal_force_N() returns this F_n for any state, and a caller must switch to aerial mode then. The
/// model never switches mode by itself.
/// Neglected, as in the paper: aerodynamic force F_a, rolling resistance F_d, the external torque tau_e
/// (INDI compensates it), and for axle_offset_z_m != 0 the moments of the contact forces about the
/// centre of mass and the pitch dependence (axle_offset_z_m (1 - cos pitch)) of the contact height.
///
/// Discretisation: classic RK4 with the stage Jacobians chained exactly; the quaternion of the result
/// is normalised, and the Jacobians include the normalisation (rows of q multiplied by
/// (I - q q^T) / |q|). derivative() and rk4_step() do not allocate.

#include <Eigen/Core>

#include "tabv/model/vehicle_params.hpp"

namespace tabv::model {

/// Locomotion mode (paper Sec. III-A): kTerrestrial = wheels on the ground (mu_g = 1), kAerial = flight.
enum class Mode { kTerrestrial, kAerial };

/// Name of a mode ("terrestrial" / "aerial").
const char* ToString(Mode mode);

/// Heading psi of an attitude q_WB = (w, x, y, z): the yaw of x_B projected on the ground plane (ZYX
/// Euler yaw), rad in (-pi, pi].
double yaw_rad_of_quaternion(double qw, double qx, double qy, double qz);

// State layout of x = [p, q, v, w].
constexpr int kNx = 13;     ///< state dimension
constexpr int kNu = 4;      ///< input dimension
constexpr int kPos = 0;     ///< p_W x, y, z at 0..2
constexpr int kQuat = 3;    ///< q_WB w, x, y, z at 3..6
constexpr int kVel = 7;     ///< v_W x, y, z at 7..9
constexpr int kOmega = 10;  ///< w_B x, y, z at 10..12
constexpr int kThrust = 0;  ///< u[0] = collective thrust T, N
constexpr int kTorque = 1;  ///< u[1..3] = body torque tau_B, N m

using State = Eigen::Matrix<double, kNx, 1>;
using Input = Eigen::Matrix<double, kNu, 1>;
using StateJacobian = Eigen::Matrix<double, kNx, kNx>;
using InputJacobian = Eigen::Matrix<double, kNx, kNu>;

/// Options of the unified model.
struct DynamicsParams {
  /// Baumgarte rate k of the terrestrial constraints (see the derivation), rad/s. Zero = pure model.
  /// Keep k * dt well below 2 for RK4 steps of dt.
  double constraint_stabilization_rate_radps = 10.0;

  bool IsValid(std::string* error) const;
};

/// Ground reactions of the terrestrial solution (defined for any state and input).
struct ContactForces {
  double normal_force_N = 0.0;   ///< F_n along z_W; negative = the vehicle would lift off
  double lateral_force_N = 0.0;  ///< F_l along y_B (side friction that prevents slip)
  double roll_torque_Nm = 0.0;   ///< tau_r about n_B (differential normal force of the two wheels)
};

/// The numbers f(x, u) is made of, derived once from VehicleParams and DynamicsParams when a
/// UnifiedDynamics is built (dynamics.cpp evaluates the model with them).
struct DynamicsConstants {
  double m = 0.0;                                   ///< mass, kg
  double g = 0.0;                                   ///< gravity, m/s^2
  double h_c = 0.0;                                 ///< contact height of the body origin on the ground, m
  double k = 0.0;                                   ///< Baumgarte rate of the terrestrial constraints, rad/s
  Eigen::Vector3d J = Eigen::Vector3d::Zero();      ///< principal inertia M, kg m^2
  Eigen::Vector3d J_inv = Eigen::Vector3d::Zero();  ///< its inverse
};

/// Immutable unified model; every method is const and allocation-free.
class UnifiedDynamics {
 public:
  /// Throws std::invalid_argument naming the bad field if the params are not valid.
  explicit UnifiedDynamics(const VehicleParams& vehicle, const DynamicsParams& options = DynamicsParams());

  /// x_dot = f(x, u) in the given mode.
  State derivative(const State& x, const Input& u, Mode mode) const;
  /// x_dot and its analytic Jacobians df/dx, df/du (either pointer may be null).
  State derivative(const State& x, const Input& u, Mode mode, StateJacobian* dfdx, InputJacobian* dfdu) const;

  /// One RK4 step of dt_s with the quaternion normalised; A = dx+/dx, B = dx+/du if not null.
  State rk4_step(const State& x, const Input& u, double dt_s, Mode mode, StateJacobian* A = nullptr,
                 InputJacobian* B = nullptr) const;

  /// Terrestrial normal force F_n for (x, u) (negative = lift-off); same as contact_forces().
  double normal_force_N(const State& x, const Input& u) const;
  /// All terrestrial ground reactions for (x, u).
  ContactForces contact_forces(const State& x, const Input& u) const;

  const VehicleParams& vehicle() const { return vehicle_; }
  const DynamicsParams& options() const { return options_; }

  /// A state at rest: position p_W, attitude q_WB (w x y z), zero velocities.
  static State make_state(const Eigen::Vector3d& p_W, const Eigen::Vector4d& q_WB, const Eigen::Vector3d& v_W,
                          const Eigen::Vector3d& w_B);

 private:
  VehicleParams vehicle_;
  DynamicsParams options_;
  DynamicsConstants c_;  ///< from vehicle_ and options_, built once in the constructor
};

}  // namespace tabv::model
