#pragma once
/// @file
/// Piecewise polynomial flat-output trajectory (the shape of tabv::msgs::Trajectory, without DDS types)
/// and its reference evaluation x_ref(t), u_ref(t) through the flatness map.
///
/// Piece i covers [t_i, t_i + duration_s) of trajectory time (t = 0 at the first piece's start) with
///   p(t) = sum_{k=0..5} coeffs[k] * tau^k,  tau = t - t_i  (MINCO, s = 3, degree 5).
/// Heading: ALONG_VELOCITY uses eq. 8 with the piece's eta in every mode; CONSTANT uses yaw_rad in aerial
/// pieces (terrestrial pieces always follow the velocity, the nonholonomic constraint demands it).
///
/// Continuity across mode changes. The ground reference thrust is constant (paper Sec. III-B) but the
/// aerial thrust at a takeoff or landing is about m g, so the terrestrial thrust schedule is blended:
/// inside transition_blend_s of a mode boundary (at most half of the terrestrial stretch) it is
/// T_c + h(t), h a quintic that is 0 (with two derivatives) at the far end of the window and matches
/// the aerial side's T, T_dot, T_ddot at the boundary. With that, x_ref and u_ref are continuous at a
/// mode boundary whenever the trajectory itself is feasible there: p_z = contact height and v_z = 0
/// (ground contact), and zero lateral acceleration a . y_C with its first two derivatives (a vehicle
/// cannot roll on the ground, so a turn cannot continue through the takeoff). The heading in the
/// aerial piece must follow the velocity (ALONG_VELOCITY) for the yaw to be continuous.
///
/// Heading hold: at construction the trajectory is sampled (2 ms) to find where the horizontal speed
/// drops below min_heading_speed_mps; there the last heading before the stop is held (at the very start,
/// the heading the vehicle leaves with; for a trajectory that never moves, yaw_rad). The same table keeps
/// psi on a continuous 2 pi branch, so psi and q_ref are continuous through the +-180 deg wrap.

#include <array>
#include <vector>

#include <Eigen/Core>

#include "tabv/model/dynamics.hpp"
#include "tabv/model/flatness.hpp"
#include "tabv/model/vehicle_params.hpp"

namespace tabv::model {

/// Heading policy of a trajectory (tabv::msgs::YawPolicy).
enum class YawPolicy {
  kAlongVelocity,  ///< psi = atan2(eta v_y, eta v_x) (eq. 8), also in the air
  kConstant,       ///< psi = yaw_rad in aerial pieces
};

/// One polynomial piece (tabv::msgs::TrajectoryPiece).
struct TrajectoryPiece {
  double duration_s = 0.0;
  /// coeffs[k] = (x, y, z) coefficient of tau^k, k = 0..5, tau in [0, duration_s].
  std::array<Eigen::Vector3d, 6> coeffs = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                           Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  Mode mode = Mode::kAerial;
  int direction = 1;  ///< eta: +1 forward, -1 backward
};

/// Reference at one time.
struct TrajectorySample {
  double t_s = 0.0;      ///< evaluated trajectory time (after clamping)
  bool clamped = false;  ///< the requested time was outside [0, duration_s()]
  int piece_index = 0;
  double piece_time_s = 0.0;  ///< tau within the piece
  Mode mode = Mode::kAerial;
  /// Terrestrial pieces: polynomial p_z minus contact height (should be 0; the reference uses the
  /// contact height regardless). 0 in the air.
  double vertical_deviation_m = 0.0;
  FlatOutput flat;  ///< flat-output derivatives p..s and the flatness inputs used
  FlatState ref;    ///< x_ref = ref.x, u_ref = ref.u, alpha_B, status
};

/// Immutable trajectory; evaluate() is allocation-free.
class Trajectory {
 public:
  /// Throws std::invalid_argument naming the piece and field at fault (no pieces, duration_s not
  /// finite and > 0, non-finite coefficient, direction not +-1) or invalid params.
  Trajectory(std::vector<TrajectoryPiece> pieces, YawPolicy yaw_policy, double yaw_rad, const VehicleParams& vehicle,
             const FlatnessParams& params = FlatnessParams());

  double duration_s() const { return start_times_.back(); }
  std::size_t num_pieces() const { return pieces_.size(); }
  const std::vector<TrajectoryPiece>& pieces() const { return pieces_; }
  YawPolicy yaw_policy() const { return yaw_policy_; }
  double yaw_rad() const { return yaw_rad_; }
  const FlatnessMap& flatness() const { return flatness_; }

  /// Index of the piece active at t_s (clamped to the trajectory) and the time within it.
  int piece_at(double t_s, double* piece_time_s) const;
  /// Mode at t_s.
  Mode mode_at(double t_s) const;
  /// Position and derivatives 1..4 at t_s: derivs[0] = p, ..., derivs[4] = snap.
  void flat_derivatives(double t_s, Eigen::Vector3d derivs[5]) const;
  /// Terrestrial reference thrust schedule T, T_dot, T_ddot at t_s (meaningful in terrestrial pieces).
  void terrestrial_thrust(double t_s, double* T, double* T_dot, double* T_ddot) const;

  /// x_ref, u_ref and the rest at t_s (trajectory time, s).
  void evaluate(double t_s, TrajectorySample* out) const;
  TrajectorySample evaluate(double t_s) const;

 private:
  struct Transition {
    double t_s;       // boundary time
    double window_s;  // > 0: terrestrial before (takeoff), < 0: terrestrial after (landing)
    double thrust_N;  // aerial-side T, T_dot, T_ddot at the boundary
    double thrust_dot_Nps;
    double thrust_ddot_Nps2;
  };
  struct HoldEvent {
    double t_s;  // time the speed dropped below the threshold
    double psi_rad;
  };

  bool is_slow(double t_s, int piece) const;
  double heading_at(double t_s, int piece) const;  // eq. 8 at a moving time, (-pi, pi]
  double bisect_speed_crossing(double t_moving, double t_slow) const;
  void build_transitions();
  void build_heading_table();

  std::vector<TrajectoryPiece> pieces_;
  std::vector<double> start_times_;  // size num_pieces + 1, last = duration
  YawPolicy yaw_policy_;
  double yaw_rad_;
  VehicleParams vehicle_;
  FlatnessMap flatness_;
  std::vector<Transition> transitions_;
  // Heading table: per piece, uniform samples; psi on a continuous branch (held value when slow).
  std::vector<int> first_sample_;
  std::vector<double> sample_dt_;
  std::vector<double> sample_psi_;
  std::vector<char> sample_slow_;
  std::vector<HoldEvent> hold_events_;
  double initial_hold_psi_ = 0.0;
};

}  // namespace tabv::model
