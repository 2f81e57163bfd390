#pragma once
/// @file
/// Back end: spatial-temporal MINCO optimisation (paper Sec. IV-B, eqs. 17-29), solved with Ceres'
/// L-BFGS (ceres::GradientProblemSolver).
///
/// Decision variables: the inner waypoints q (3 x (M-1)) and unconstrained times tau (M) with
/// T_i = time_from_tau(tau_i) (minco.hpp). Cost (eq. 20 with the jerk energy MINCO is built on):
///   K = lambda_t J_t + lambda_s J_s + lambda_c J_c + lambda_n J_n + w_e J_e
///   J_t = sum_i T_i                                                                (eq. 21)
///   J_s = sum_ij max(|v|^2 - v_max^2, 0) + max(|a|^2 - a_max^2, 0)                 (eqs. 22-23)
///         + l_i w_h (p_z - z_ground)^2          (height fixed on terrestrial pieces, eq. 23 note;
///                                                v and a are horizontal there)
///   J_c = sum_ij max(d_s - E(p), 0)                                                (eq. 24)
///   J_n = sum_ij l_i [max(phi_dot^2 - Omega_max^2, 0) + max(phi_ddot^2 - alpha_max^2, 0)] (eqs. 27-29)
///   J_e = sum_i int_0^T_i |p'''|^2 dt
/// with samples p_ij = p_i(j T_i / kappa), j = 0..kappa-1 (the paper's sums), phi_dot and phi_ddot
/// from eqs. 25-26 (eta cancels: atan2(eta y, eta x) has the same derivatives for eta = +-1). The J_n
/// terms of a sample are faded in by a smooth ramp of its horizontal speed (0 below
/// min_heading_speed_mps, 1 above twice that): the equations are singular at v = 0.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tabv/model/trajectory.hpp"
#include "tabv/model/vehicle_params.hpp"
#include "tabv/planner/distance_field.hpp"
#include "tabv/planner/minco.hpp"
#include "tabv/planner/planner_params.hpp"
#include "tabv/planner/types.hpp"

namespace tabv::planner {

/// Values of the cost terms (unweighted) and the weighted total.
struct CostTerms {
  double time = 0.0;          ///< J_t, s
  double state = 0.0;         ///< J_s
  double collision = 0.0;     ///< J_c, m
  double nonholonomic = 0.0;  ///< J_n
  double energy = 0.0;        ///< J_e
  double extra = 0.0;         ///< a SamplePenalty's value (weighted by the penalty itself)
  double total = 0.0;         ///< weighted sum
};

/// Which terms an evaluation includes (all by default; tests switch them on one at a time).
struct CostMask {
  bool time = true;
  bool state = true;
  bool collision = true;
  bool nonholonomic = true;
  bool energy = true;
};

/// A per-sample penalty added to the cost of eqs. 21-29 by another planner built on this refiner
/// (the RA-L 2022 baseline's curvature term, components/baseline). It sees each sample of the
/// paper's sums, p_ij = p_i(j T_i / kappa), with its piece's mode.
class SamplePenalty {
 public:
  virtual ~SamplePenalty() = default;
  /// Returns the sample's weighted penalty and adds its weighted gradient with respect to p, v, a
  /// and j to the four g_* (never null).
  virtual double evaluate(Mode mode, const Eigen::Vector3d& p, const Eigen::Vector3d& v, const Eigen::Vector3d& a,
                          const Eigen::Vector3d& j, Eigen::Vector3d* g_p, Eigen::Vector3d* g_v, Eigen::Vector3d* g_a,
                          Eigen::Vector3d* g_j) const = 0;
};

/// The cost a refiner optimises when it is not exactly the paper's: terms switched off and one
/// extra per-sample penalty (the default is the paper's cost).
struct CostVariant {
  CostMask mask;
  std::shared_ptr<const SamplePenalty> extra;
};

/// Initial guess and fixed data of one refinement.
struct RefinerProblem {
  Pva head = Pva::Zero();       ///< [p v a] at the start
  Pva tail = Pva::Zero();       ///< [p v a] at the goal
  Eigen::Matrix3Xd waypoints;   ///< inner waypoints, 3 x (M-1)
  Eigen::VectorXd durations;    ///< M piece durations, s
  std::vector<Mode> modes;      ///< l_i per piece
  std::vector<int> directions;  ///< eta per piece
};

/// Heading rate and acceleration of eqs. 25-26 from v, a, j (horizontal parts used), and optionally
/// their gradients with respect to v, a, j (3-vectors, z = 0). Returns false (outputs untouched)
/// below min_speed.
bool heading_derivatives(const Eigen::Vector3d& v, const Eigen::Vector3d& a, const Eigen::Vector3d& j, double min_speed,
                         double* phi_dot, double* phi_ddot, Eigen::Vector3d* dphi_dot_dv = nullptr,
                         Eigen::Vector3d* dphi_dot_da = nullptr, Eigen::Vector3d* dphi_ddot_dv = nullptr,
                         Eigen::Vector3d* dphi_ddot_da = nullptr, Eigen::Vector3d* dphi_ddot_dj = nullptr);

/// The objective over (q, T): holds the MINCO workspace and the collision samples' last queries.
/// Not thread-safe; one per solve.
class TrajectoryCost {
 public:
  TrajectoryCost(const RefinerOptions& options, const PlannerLimits& limits, double ground_body_height_m,
                 const DistanceField* field, const RefinerProblem& problem, CostMask mask = CostMask(),
                 const SamplePenalty* extra = nullptr);

  int num_pieces() const { return m_; }
  /// Cost at (q, T) and, if grad_q / grad_T are not null, its gradient. terms (optional) gets the
  /// unweighted values.
  double evaluate(const Eigen::Matrix3Xd& q, const Eigen::VectorXd& T, Eigen::Matrix3Xd* grad_q,
                  Eigen::VectorXd* grad_T, CostTerms* terms = nullptr);
  const MincoS3& minco() const { return minco_; }

 private:
  RefinerOptions options_;
  PlannerLimits limits_;
  double ground_z_;
  double z_top_;  ///< top of the flight band, limits.ground_height_m + limits.max_flight_height_m
  const DistanceField* field_;
  std::vector<Mode> modes_;
  CostMask mask_;
  const SamplePenalty* extra_;
  int m_;
  MincoS3 minco_;
  Eigen::MatrixXd grad_c_;
  Eigen::VectorXd partial_T_;
  /// Per sample (i kappa + j): the point last queried for J_c and its distance less d_s. A sample
  /// within that margin (L1) of it is clear without a query (DistanceField's contract).
  std::vector<Eigen::Vector3d> clear_anchor_;
  std::vector<double> clear_margin_;
  bool has_box_ = false;  ///< the field's bounds (x, y) are known: leaving them costs in J_s
  Eigen::Vector3d box_lo_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d box_hi_ = Eigen::Vector3d::Zero();
};

/// How a refinement ended (mirrors ceres::TerminationType, plus input errors).
enum class RefinerStatus {
  kConverged,      ///< a Ceres convergence criterion was met
  kNoConvergence,  ///< iteration or time limit: the last iterate is returned (verify it)
  kFailure,        ///< Ceres failed (line search, non-finite cost)
  kInvalidInput,   ///< bad problem or options; no trajectory
};
const char* ToString(RefinerStatus status);

/// Ceres-style summary of one refinement.
struct RefinerSummary {
  RefinerStatus status = RefinerStatus::kInvalidInput;
  std::string message;
  int iterations = 0;
  int cost_evaluations = 0;
  CostTerms initial;
  CostTerms final;
  double time_s = 0.0;
  std::string BriefReport() const;
};

/// Refined trajectory: MINCO pieces in the model's trajectory type.
struct RefinerResult {
  std::vector<model::TrajectoryPiece> pieces;
  Eigen::Matrix3Xd waypoints;
  Eigen::VectorXd durations;
};

class MincoRefiner {
 public:
  /// Throws std::invalid_argument for invalid options or limits. variant: the paper's cost by default.
  MincoRefiner(const RefinerOptions& options, const PlannerLimits& limits, const model::VehicleParams& vehicle,
               CostVariant variant = CostVariant());

  /// Optimises the problem; *result is filled unless summary->status == kInvalidInput.
  void Refine(const RefinerProblem& problem, const DistanceField& field, RefinerResult* result,
              RefinerSummary* summary) const;

  const RefinerOptions& options() const { return options_; }
  double ground_body_height_m() const { return ground_z_; }

 private:
  RefinerOptions options_;
  PlannerLimits limits_;
  double ground_z_;
  CostVariant variant_;
};

/// Pieces of the model trajectory type from MINCO coefficients.
std::vector<model::TrajectoryPiece> to_pieces(const MincoS3& minco, const std::vector<Mode>& modes,
                                              const std::vector<int>& directions);

}  // namespace tabv::planner
