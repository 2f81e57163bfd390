#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace tabv {
namespace nmpc {

/// Options of DenseQp.
struct DenseQpOptions {
  /// Maximum number of active-set changes (adds + drops) per solve.
  int max_iterations = 400;
  /// A constraint counts as violated when its residual, divided by the norm of its row, is below
  /// -feasibility_tol (units of the variables).
  double feasibility_tol = 1e-9;
  /// A new constraint is linearly dependent on the active ones when the part of J^T n outside the
  /// active subspace is smaller than dependency_tol * |J^T n|.
  double dependency_tol = 1e-11;

  /// Returns false and writes a message naming the field when an option is out of range.
  bool IsValid(std::string* error) const;
};

/// Result status of DenseQp::Solve.
enum class QpStatus {
  kSolved,          ///< KKT point found (unique: the Hessian is positive definite).
  kInfeasible,      ///< The constraints have no common point (a dual ray was found).
  kMaxIterations,   ///< max_iterations reached before convergence.
  kNotFactorized,   ///< Solve called before a successful Factorize.
  kNumericalError,  ///< Non-finite data or breakdown of the factorisation.
};

/// Human-readable name of a status ("solved", "infeasible", ...).
const char* ToString(QpStatus status);

/// What one solve did.
struct QpSummary {
  QpStatus status = QpStatus::kNotFactorized;
  const char* message = "";    ///< static text, never allocated
  int iterations = 0;          ///< active-set changes (adds + drops)
  double objective = 0.0;      ///< 1/2 x'Hx + g'x at the returned x
  int num_active_bounds = 0;   ///< active variable bounds at the solution
  int num_active_general = 0;  ///< active general rows (equalities included)
};

/// Strictly convex dense QP with variable bounds and general two-sided rows,
///
///   min_x  1/2 x' H x + g' x
///   s.t.   lb  <= x   <= ub          (bounds; lb_j = ub_j fixes x_j, +-inf allowed)
///          lbA <= A x <= ubA         (general rows; lbA_k = ubA_k makes row k an equality)
///
/// solved with the dual active-set method of Goldfarb and Idnani (Math. Programming 27, 1983):
/// start from the unconstrained minimiser, add the most violated constraint, drop constraints whose
/// multiplier would turn negative, keep J = L^-T Q and the upper-triangular R of the active normals
/// up to date with Givens rotations. The dual method needs no feasible starting point and detects
/// infeasibility, which the NMPC uses to relax its state constraints.
///
/// The split into Factorize (Cholesky of H, J = L^-T, O(n^3)) and Solve (O(n^2) per active-set
/// change) is the preparation/feedback split of the real-time iteration: H is known before the
/// state arrives, g and the bounds only after. All storage is allocated in the constructor;
/// Factorize and Solve do not allocate.
class DenseQp {
 public:
  /// Storage for num_variables variables and up to max_general_rows general rows.
  DenseQp(int num_variables, int max_general_rows, const DenseQpOptions& options = {});
  DenseQp(const DenseQp&) = delete;
  DenseQp& operator=(const DenseQp&) = delete;

  int num_variables() const { return n_; }
  int max_general_rows() const { return max_rows_; }

  /// Cholesky factorisation of H (only the lower triangle is read). Returns false when H is not
  /// positive definite or not finite; Solve then returns kNotFactorized.
  bool Factorize(const Eigen::Ref<const Eigen::MatrixXd>& H);

  /// Solves with the last factorised H. A has num_rows rows (num_rows <= max_general_rows); it may be
  /// empty. x receives the solution (also on failure: the last iterate, finite).
  QpSummary Solve(const Eigen::Ref<const Eigen::VectorXd>& g, const Eigen::Ref<const Eigen::VectorXd>& lb,
                  const Eigen::Ref<const Eigen::VectorXd>& ub, const Eigen::Ref<const Eigen::MatrixXd>& A,
                  const Eigen::Ref<const Eigen::VectorXd>& lbA, const Eigen::Ref<const Eigen::VectorXd>& ubA,
                  Eigen::Ref<Eigen::VectorXd> x);

  /// Multipliers of the last solve, sign convention H x + g = lambda_bounds + A' lambda_general,
  /// lambda >= 0 at an active lower bound, <= 0 at an active upper bound, 0 when inactive.
  const Eigen::VectorXd& lambda_bounds() const { return lambda_bounds_; }
  const Eigen::VectorXd& lambda_general() const { return lambda_general_; }

 private:
  // A one-sided constraint n'x >= b: bound j (id j) or general row k (id n + k), with a sign.
  struct Constraint {
    int id;
    double sign;
  };

  double Residual(const Constraint& c, const Eigen::Ref<const Eigen::MatrixXd>& A,
                  const Eigen::Ref<const Eigen::VectorXd>& lb, const Eigen::Ref<const Eigen::VectorXd>& ub,
                  const Eigen::Ref<const Eigen::VectorXd>& lbA, const Eigen::Ref<const Eigen::VectorXd>& ubA,
                  const Eigen::Ref<const Eigen::VectorXd>& x) const;
  void ComputeD(const Constraint& c, const Eigen::Ref<const Eigen::MatrixXd>& A);  // d_ = J' n
  void AddToActiveSet(const Constraint& c, bool is_equality);
  void DropFromActiveSet(int k);

  int n_;
  int max_rows_;
  DenseQpOptions options_;
  bool factorized_ = false;

  Eigen::MatrixXd H_;  // copy of the factorised Hessian (objective, lower triangle mirrored)
  Eigen::MatrixXd J_;  // L^-T Q
  Eigen::MatrixXd R_;  // upper triangular, top-left q x q used
  Eigen::MatrixXd L_;  // Cholesky factor
  Eigen::MatrixXd X_;  // L^-1
  Eigen::MatrixXd W_;  // workspace of the triangular inversion
  Eigen::VectorXd d_;  // J' n of the constraint being added
  Eigen::VectorXd z_;  // primal step direction
  Eigen::VectorXd r_;  // dual step direction
  Eigen::VectorXd u_;  // multipliers of the active set (+ the one being added)
  Eigen::VectorXd row_norm_;
  Eigen::VectorXd lambda_bounds_;
  Eigen::VectorXd lambda_general_;
  std::vector<Constraint> active_;  // [n] active constraints, in the order of R's columns
  std::vector<char> active_is_equality_;
  std::vector<signed char> bound_state_;  // 0 free, +1 lower active, -1 upper, 2 equality
  std::vector<signed char> row_state_;    // same for general rows, 3 = zero row (ignored)
  int q_ = 0;                             // number of active constraints
};

}  // namespace nmpc
}  // namespace tabv
