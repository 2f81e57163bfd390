// Dual active-set QP of Goldfarb and Idnani (1983), "A numerically stable dual method for solving
// strictly convex quadratic programs", Math. Programming 27:1-33. Notation follows the paper:
// H = L L', J = L^-T Q, J' N = [R; 0] for the matrix N of active normals, primal step z = J2 J2' n,
// dual step r = R^-1 J1' n.
#include "tabv/nmpc/dense_qp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

namespace tabv {
namespace nmpc {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Givens rotation (c, s) with [c s; -s c] [a; b] = [rho; 0].
void MakeGivens(double a, double b, double* c, double* s, double* rho) {
  if (b == 0.0) {
    *c = 1.0;
    *s = 0.0;
    *rho = a;
    return;
  }
  const double h = std::hypot(a, b);
  *c = a / h;
  *s = b / h;
  *rho = h;
}

// Columns i, k of M <- [M_i, M_k] [c -s; s c] (i.e. M <- M G' for the rotation G above).
void RotateColumns(Eigen::MatrixXd* M, int i, int k, double c, double s) {
  for (int row = 0; row < M->rows(); ++row) {
    const double a = (*M)(row, i);
    const double b = (*M)(row, k);
    (*M)(row, i) = c * a + s * b;
    (*M)(row, k) = -s * a + c * b;
  }
}

// X = L^-1 for lower-triangular L (only the lower triangle of L is read); W is workspace.
void InvertLowerTriangular(const Eigen::Ref<const Eigen::MatrixXd>& L, Eigen::Ref<Eigen::MatrixXd> X,
                           Eigen::Ref<Eigen::MatrixXd> W) {
  const int n = static_cast<int>(L.rows());
  if (n <= 16) {
    X.setIdentity();
    L.triangularView<Eigen::Lower>().solveInPlace(X);
    return;
  }
  const int h = (n / 2 + 3) / 4 * 4;
  const int m = n - h;
  InvertLowerTriangular(L.topLeftCorner(h, h), X.topLeftCorner(h, h), W);
  InvertLowerTriangular(L.bottomRightCorner(m, m), X.bottomRightCorner(m, m), W);
  X.topRightCorner(h, m).setZero();
  auto w = W.topLeftCorner(m, h);
  w.noalias() = L.bottomLeftCorner(m, h) * X.topLeftCorner(h, h).triangularView<Eigen::Lower>();
  X.bottomLeftCorner(m, h).noalias() = -(X.bottomRightCorner(m, m).triangularView<Eigen::Lower>() * w);
}

}  // namespace

bool DenseQpOptions::IsValid(std::string* error) const {
  auto fail = [error](const char* text) {
    if (error != nullptr) *error = text;
    return false;
  };
  if (max_iterations < 1) return fail("DenseQpOptions.max_iterations must be >= 1");
  if (!(feasibility_tol > 0.0) || !std::isfinite(feasibility_tol)) {
    return fail("DenseQpOptions.feasibility_tol must be positive and finite");
  }
  if (!(dependency_tol > 0.0) || !(dependency_tol < 1e-3)) {
    return fail("DenseQpOptions.dependency_tol must be in (0, 1e-3)");
  }
  return true;
}

const char* ToString(QpStatus status) {
  switch (status) {
    case QpStatus::kSolved:
      return "solved";
    case QpStatus::kInfeasible:
      return "infeasible";
    case QpStatus::kMaxIterations:
      return "max_iterations";
    case QpStatus::kNotFactorized:
      return "not_factorized";
    case QpStatus::kNumericalError:
      return "numerical_error";
  }
  return "unknown";
}

DenseQp::DenseQp(int num_variables, int max_general_rows, const DenseQpOptions& options)
    : n_(num_variables), max_rows_(max_general_rows), options_(options) {
  if (n_ < 1) n_ = 1;
  if (max_rows_ < 0) max_rows_ = 0;
  H_.setZero(n_, n_);
  J_.setZero(n_, n_);
  R_.setZero(n_, n_);
  L_.setZero(n_, n_);
  X_.setZero(n_, n_);
  W_.setZero(n_, n_);
  d_.setZero(n_);
  z_.setZero(n_);
  r_.setZero(n_);
  u_.setZero(n_ + 1);
  row_norm_.setZero(max_rows_);
  lambda_bounds_.setZero(n_);
  lambda_general_.setZero(max_rows_);
  active_.assign(static_cast<size_t>(n_), Constraint{0, 1.0});
  active_is_equality_.assign(static_cast<size_t>(n_), 0);
  bound_state_.assign(static_cast<size_t>(n_), 0);
  row_state_.assign(static_cast<size_t>(max_rows_), 0);
}

bool DenseQp::Factorize(const Eigen::Ref<const Eigen::MatrixXd>& H) {
  factorized_ = false;
  if (H.rows() != n_ || H.cols() != n_) return false;
  // Mirror the lower triangle and factorise in place (left-looking Cholesky, column by column).
  for (int j = 0; j < n_; ++j) {
    for (int i = j; i < n_; ++i) {
      const double h = H(i, j);
      if (!std::isfinite(h)) return false;
      H_(i, j) = h;
      H_(j, i) = h;
    }
  }
  // Blocked in-place Cholesky (Eigen, vectorised), H = L L'.
  L_ = H_;
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(L_);
  if (llt.info() != Eigen::Success) return false;
  // J = L^-T, through X = L^-1 by recursive blocks (two triangular products per level):
  // [L11 0; L21 L22]^-1 = [X11 0; -X22 L21 X11, X22].
  InvertLowerTriangular(L_, X_, W_);
  J_ = X_.transpose();
  if (!J_.allFinite()) return false;
  factorized_ = true;
  return true;
}

double DenseQp::Residual(const Constraint& c, const Eigen::Ref<const Eigen::MatrixXd>& A,
                         const Eigen::Ref<const Eigen::VectorXd>& lb, const Eigen::Ref<const Eigen::VectorXd>& ub,
                         const Eigen::Ref<const Eigen::VectorXd>& lbA, const Eigen::Ref<const Eigen::VectorXd>& ubA,
                         const Eigen::Ref<const Eigen::VectorXd>& x) const {
  if (c.id < n_) {
    const int j = c.id;
    return c.sign > 0.0 ? x(j) - lb(j) : ub(j) - x(j);
  }
  const int k = c.id - n_;
  const double ax = A.row(k).dot(x);
  return c.sign > 0.0 ? ax - lbA(k) : ubA(k) - ax;
}

void DenseQp::ComputeD(const Constraint& c, const Eigen::Ref<const Eigen::MatrixXd>& A) {
  if (c.id < n_) {
    d_ = c.sign * J_.row(c.id).transpose();
  } else {
    const int k = c.id - n_;
    for (int col = 0; col < n_; ++col) d_(col) = c.sign * J_.col(col).dot(A.row(k));
  }
}

void DenseQp::AddToActiveSet(const Constraint& c, bool is_equality) {
  // Rotate d(q+1:n) into d(q) and apply the same rotations to the columns of J (J <- J G').
  for (int j = n_ - 1; j > q_; --j) {
    double cs = 1.0;
    double sn = 0.0;
    double rho = 0.0;
    MakeGivens(d_(j - 1), d_(j), &cs, &sn, &rho);
    if (sn == 0.0) continue;
    d_(j - 1) = rho;
    d_(j) = 0.0;
    RotateColumns(&J_, j - 1, j, cs, sn);
  }
  R_.col(q_).head(q_ + 1) = d_.head(q_ + 1);
  active_[static_cast<size_t>(q_)] = c;
  active_is_equality_[static_cast<size_t>(q_)] = is_equality ? 1 : 0;
  const signed char state = is_equality ? 2 : (c.sign > 0.0 ? 1 : -1);
  if (c.id < n_) {
    bound_state_[static_cast<size_t>(c.id)] = state;
  } else {
    row_state_[static_cast<size_t>(c.id - n_)] = state;
  }
  ++q_;
}

void DenseQp::DropFromActiveSet(int k) {
  const Constraint c = active_[static_cast<size_t>(k)];
  if (c.id < n_) {
    bound_state_[static_cast<size_t>(c.id)] = 0;
  } else {
    row_state_[static_cast<size_t>(c.id - n_)] = 0;
  }
  // Remove column k of R and entry k of the multipliers (u has q+1 entries: the last one belongs
  // to the constraint being added).
  for (int j = k; j < q_ - 1; ++j) {
    R_.col(j).head(j + 2) = R_.col(j + 1).head(j + 2);
    active_[static_cast<size_t>(j)] = active_[static_cast<size_t>(j + 1)];
    active_is_equality_[static_cast<size_t>(j)] = active_is_equality_[static_cast<size_t>(j + 1)];
  }
  for (int j = k; j < q_; ++j) u_(j) = u_(j + 1);
  // R is now upper Hessenberg in columns k..q-2: restore the triangle with rotations of rows j, j+1,
  // applied to the columns j, j+1 of J as well.
  for (int j = k; j < q_ - 1; ++j) {
    double cs = 1.0;
    double sn = 0.0;
    double rho = 0.0;
    MakeGivens(R_(j, j), R_(j + 1, j), &cs, &sn, &rho);
    if (sn == 0.0) continue;
    R_(j, j) = rho;
    R_(j + 1, j) = 0.0;
    for (int col = j + 1; col < q_ - 1; ++col) {
      const double a = R_(j, col);
      const double b = R_(j + 1, col);
      R_(j, col) = cs * a + sn * b;
      R_(j + 1, col) = -sn * a + cs * b;
    }
    RotateColumns(&J_, j, j + 1, cs, sn);
  }
  --q_;
}

QpSummary DenseQp::Solve(const Eigen::Ref<const Eigen::VectorXd>& g, const Eigen::Ref<const Eigen::VectorXd>& lb,
                         const Eigen::Ref<const Eigen::VectorXd>& ub, const Eigen::Ref<const Eigen::MatrixXd>& A,
                         const Eigen::Ref<const Eigen::VectorXd>& lbA, const Eigen::Ref<const Eigen::VectorXd>& ubA,
                         Eigen::Ref<Eigen::VectorXd> x) {
  QpSummary summary;
  lambda_bounds_.setZero();
  lambda_general_.setZero();
  const int m = static_cast<int>(A.rows());
  if (!factorized_) {
    summary.status = QpStatus::kNotFactorized;
    summary.message = "Factorize has not succeeded for the current Hessian";
    return summary;
  }
  if (g.size() != n_ || lb.size() != n_ || ub.size() != n_ || x.size() != n_ || m > max_rows_ ||
      (m > 0 && A.cols() != n_) || lbA.size() < m || ubA.size() < m) {
    summary.status = QpStatus::kNumericalError;
    summary.message = "QP data has the wrong dimensions";
    return summary;
  }
  if (!g.allFinite() || (m > 0 && !A.allFinite())) {
    summary.status = QpStatus::kNumericalError;
    summary.message = "QP gradient or constraint matrix is not finite";
    x.setZero();
    return summary;
  }
  for (int j = 0; j < n_; ++j) {
    if (std::isnan(lb(j)) || std::isnan(ub(j)) || lb(j) > ub(j) || lb(j) == kInf || ub(j) == -kInf) {
      summary.status = QpStatus::kInfeasible;
      summary.message = "a variable has an empty bound interval";
      x.setZero();
      return summary;
    }
    bound_state_[static_cast<size_t>(j)] = 0;
  }
  const double tol = options_.feasibility_tol;
  for (int k = 0; k < m; ++k) {
    row_state_[static_cast<size_t>(k)] = 0;
    if (std::isnan(lbA(k)) || std::isnan(ubA(k)) || lbA(k) > ubA(k) || lbA(k) == kInf || ubA(k) == -kInf) {
      summary.status = QpStatus::kInfeasible;
      summary.message = "a general row has an empty bound interval";
      x.setZero();
      return summary;
    }
    row_norm_(k) = A.row(k).norm();
    if (row_norm_(k) == 0.0) {
      // 0 in [lbA, ubA] or nothing can satisfy the row.
      if (lbA(k) > tol || ubA(k) < -tol) {
        summary.status = QpStatus::kInfeasible;
        summary.message = "a zero general row has bounds that exclude 0";
        x.setZero();
        return summary;
      }
      row_state_[static_cast<size_t>(k)] = 3;  // ignored
    }
  }

  // Unconstrained minimiser x = -H^-1 g = -J J' g.
  z_.noalias() = J_.transpose() * g;
  x.noalias() = -J_ * z_;
  q_ = 0;
  int iterations = 0;

  // One "add constraint p" sequence of the dual method: partial steps that drop constraints until
  // the full step makes p active. Returns false with a status in summary on failure.
  auto add_constraint = [&](Constraint p, bool is_equality, double norm) -> bool {
    u_(q_) = 0.0;
    while (true) {
      if (iterations >= options_.max_iterations) {
        summary.status = QpStatus::kMaxIterations;
        summary.message = "QP reached max_iterations";
        return false;
      }
      ComputeD(p, A);
      const int free_dims = n_ - q_;
      const double d2_norm2 = d_.tail(free_dims).squaredNorm();
      const double d_norm2 = d_.squaredNorm();
      const bool dependent = d2_norm2 <= options_.dependency_tol * options_.dependency_tol * d_norm2;
      // z = J2 d2 and r = R^-1 d1.
      if (!dependent) {
        z_.noalias() = J_.rightCols(free_dims) * d_.tail(free_dims);
      }
      if (q_ > 0) {
        r_.head(q_) = d_.head(q_);
        R_.topLeftCorner(q_, q_).triangularView<Eigen::Upper>().solveInPlace(r_.head(q_));
      }
      // Dual (partial) step: the largest step that keeps the inequality multipliers >= 0.
      double t1 = kInf;
      int drop = -1;
      for (int j = 0; j < q_; ++j) {
        if (active_is_equality_[static_cast<size_t>(j)] != 0) continue;
        if (r_(j) > 0.0) {
          const double ratio = u_(j) / r_(j);
          if (ratio < t1) {
            t1 = ratio;
            drop = j;
          }
        }
      }
      const double s = Residual(p, A, lb, ub, lbA, ubA, x);
      if (dependent) {
        if (is_equality && std::abs(s) <= tol * norm) return true;  // redundant equality: skip
        if (drop < 0) {
          summary.status = QpStatus::kInfeasible;
          summary.message = "QP constraints are infeasible";
          return false;
        }
        u_.head(q_) -= t1 * r_.head(q_);
        u_(q_) += t1;
        DropFromActiveSet(drop);
        ++iterations;
        continue;
      }
      const double t2 = std::max(0.0, -s / d2_norm2);  // full step
      const double t = std::min(t1, t2);
      x += t * z_;
      if (q_ > 0) u_.head(q_) -= t * r_.head(q_);
      u_(q_) += t;
      ++iterations;
      if (t2 <= t1) {
        AddToActiveSet(p, is_equality);
        return true;
      }
      DropFromActiveSet(drop);
    }
  };

  // Equalities first (they are never dropped).
  bool ok = true;
  for (int j = 0; j < n_ && ok; ++j) {
    if (lb(j) != ub(j)) continue;
    Constraint c{j, 1.0};
    if (Residual(c, A, lb, ub, lbA, ubA, x) > 0.0) c.sign = -1.0;
    ok = add_constraint(c, true, 1.0);
  }
  for (int k = 0; k < m && ok; ++k) {
    if (lbA(k) != ubA(k) || row_state_[static_cast<size_t>(k)] == 3) continue;
    Constraint c{n_ + k, 1.0};
    if (Residual(c, A, lb, ub, lbA, ubA, x) > 0.0) c.sign = -1.0;
    ok = add_constraint(c, true, row_norm_(k));
  }
  // Inequalities: add the most violated until none is violated.
  while (ok) {
    double worst = -tol;
    Constraint p{-1, 1.0};
    double p_norm = 1.0;
    for (int j = 0; j < n_; ++j) {
      if (bound_state_[static_cast<size_t>(j)] != 0 || lb(j) == ub(j)) continue;
      const double s_lo = x(j) - lb(j);
      const double s_up = ub(j) - x(j);
      if (s_lo < worst) {
        worst = s_lo;
        p = Constraint{j, 1.0};
      }
      if (s_up < worst) {
        worst = s_up;
        p = Constraint{j, -1.0};
      }
    }
    for (int k = 0; k < m; ++k) {
      if (row_state_[static_cast<size_t>(k)] != 0 || lbA(k) == ubA(k)) continue;
      const double ax = A.row(k).dot(x);
      const double s_lo = (ax - lbA(k)) / row_norm_(k);
      const double s_up = (ubA(k) - ax) / row_norm_(k);
      if (s_lo < worst) {
        worst = s_lo;
        p = Constraint{n_ + k, 1.0};
        p_norm = row_norm_(k);
      }
      if (s_up < worst) {
        worst = s_up;
        p = Constraint{n_ + k, -1.0};
        p_norm = row_norm_(k);
      }
    }
    if (p.id < 0) {
      summary.status = QpStatus::kSolved;
      summary.message = "solved";
      break;
    }
    ok = add_constraint(p, false, p_norm);
  }

  summary.iterations = iterations;
  if (!x.allFinite()) {
    summary.status = QpStatus::kNumericalError;
    summary.message = "QP iterate became non-finite";
    x.setZero();
    return summary;
  }
  for (int j = 0; j < q_; ++j) {
    const Constraint& c = active_[static_cast<size_t>(j)];
    if (c.id < n_) {
      lambda_bounds_(c.id) = c.sign * u_(j);
      ++summary.num_active_bounds;
    } else {
      lambda_general_(c.id - n_) = c.sign * u_(j);
      ++summary.num_active_general;
    }
  }
  z_.noalias() = H_ * x;
  summary.objective = 0.5 * x.dot(z_) + g.dot(x);
  return summary;
}

}  // namespace nmpc
}  // namespace tabv
