// Tests of the dual active-set QP: KKT conditions on NMPC-sized instances, agreement with an
// independent brute-force enumeration of active sets on small instances, infeasibility detection.
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "tabv/nmpc/dense_qp.hpp"

namespace tabv {
namespace nmpc {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct QpInstance {
  Eigen::MatrixXd H;
  Eigen::VectorXd g, lb, ub;
  Eigen::MatrixXd A;
  Eigen::VectorXd lbA, ubA;
};

// A random strictly convex instance with condition number up to ~cond.
QpInstance RandomInstance(int n, int m, std::mt19937* rng, double cond = 1e3, double eq_fraction = 0.2) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  QpInstance qp;
  Eigen::MatrixXd Q = Eigen::MatrixXd::NullaryExpr(n, n, [&]() { return normal(*rng); });
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(Q);
  Eigen::MatrixXd U = qr.householderQ();
  Eigen::VectorXd eig(n);
  for (int i = 0; i < n; ++i) eig(i) = std::pow(cond, uniform(*rng));
  qp.H = U * eig.asDiagonal() * U.transpose();
  qp.g = Eigen::VectorXd::NullaryExpr(n, [&]() { return 3.0 * normal(*rng); }) * std::sqrt(cond);
  qp.lb.resize(n);
  qp.ub.resize(n);
  for (int i = 0; i < n; ++i) {
    qp.lb(i) = -1.0 - uniform(*rng);
    qp.ub(i) = 1.0 + uniform(*rng);
    if (uniform(*rng) < 0.1) qp.lb(i) = -kInf;
    if (uniform(*rng) < 0.1) qp.ub(i) = kInf;
  }
  qp.A = Eigen::MatrixXd::NullaryExpr(m, n, [&]() { return normal(*rng); });
  qp.lbA.resize(m);
  qp.ubA.resize(m);
  for (int k = 0; k < m; ++k) {
    const double center = 0.5 * normal(*rng);
    if (uniform(*rng) < eq_fraction) {
      qp.lbA(k) = qp.ubA(k) = center;
    } else {
      qp.lbA(k) = center - uniform(*rng);
      qp.ubA(k) = center + uniform(*rng);
      if (uniform(*rng) < 0.2) qp.ubA(k) = kInf;
    }
  }
  return qp;
}

double Objective(const QpInstance& qp, const Eigen::VectorXd& x) { return 0.5 * x.dot(qp.H * x) + qp.g.dot(x); }

// Independent reference: enumerate every assignment {inactive, lower, upper} of the constraints,
// solve the equality-constrained KKT system with a full-pivoting LU, keep the KKT points (primal
// feasible, multipliers of the right sign). A strictly convex QP has at most one.
bool BruteForce(const QpInstance& qp, Eigen::VectorXd* x_best) {
  const int n = static_cast<int>(qp.g.size());
  const int m = static_cast<int>(qp.A.rows());
  const int nc = n + m;
  std::vector<int> state(static_cast<size_t>(nc), 0);  // 0 inactive, 1 lower, 2 upper
  bool found = false;
  double best = kInf;
  auto normal_of = [&](int c) -> Eigen::VectorXd {
    if (c < n) return Eigen::VectorXd::Unit(n, c);
    return qp.A.row(c - n).transpose();
  };
  auto lo = [&](int c) { return c < n ? qp.lb(c) : qp.lbA(c - n); };
  auto hi = [&](int c) { return c < n ? qp.ub(c) : qp.ubA(c - n); };
  while (true) {
    std::vector<int> act;
    bool valid = true;
    for (int c = 0; c < nc; ++c) {
      const bool eq = lo(c) == hi(c);
      if (eq && state[static_cast<size_t>(c)] != 1) valid = false;  // equalities: only "lower"
      if (state[static_cast<size_t>(c)] == 1 && !std::isfinite(lo(c))) valid = false;
      if (state[static_cast<size_t>(c)] == 2 && !std::isfinite(hi(c))) valid = false;
      if (state[static_cast<size_t>(c)] != 0) act.push_back(c);
    }
    if (valid && static_cast<int>(act.size()) <= n) {
      const int q = static_cast<int>(act.size());
      Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + q, n + q);
      Eigen::VectorXd rhs(n + q);
      K.topLeftCorner(n, n) = qp.H;
      rhs.head(n) = -qp.g;
      for (int i = 0; i < q; ++i) {
        const int c = act[static_cast<size_t>(i)];
        const Eigen::VectorXd a = normal_of(c);
        K.block(0, n + i, n, 1) = -a;
        K.block(n + i, 0, 1, n) = a.transpose();
        rhs(n + i) = state[static_cast<size_t>(c)] == 1 ? lo(c) : hi(c);
      }
      Eigen::FullPivLU<Eigen::MatrixXd> lu(K);
      if (lu.isInvertible()) {
        const Eigen::VectorXd sol = lu.solve(rhs);
        const Eigen::VectorXd x = sol.head(n);
        bool kkt = true;
        for (int c = 0; c < nc && kkt; ++c) {
          const double v = normal_of(c).dot(x);
          if (v < lo(c) - 1e-9 || v > hi(c) + 1e-9) kkt = false;
        }
        for (int i = 0; i < q && kkt; ++i) {
          const int c = act[static_cast<size_t>(i)];
          if (lo(c) == hi(c)) continue;
          const double mu = sol(n + i);
          if (state[static_cast<size_t>(c)] == 1 && mu < -1e-9) kkt = false;
          if (state[static_cast<size_t>(c)] == 2 && mu > 1e-9) kkt = false;
        }
        if (kkt) {
          const double f = Objective(qp, x);
          if (f < best) {
            best = f;
            *x_best = x;
          }
          found = true;
        }
      }
    }
    int c = 0;
    while (c < nc && state[static_cast<size_t>(c)] == 2) state[static_cast<size_t>(c++)] = 0;
    if (c == nc) break;
    ++state[static_cast<size_t>(c)];
  }
  return found;
}

// Stationarity, primal feasibility, dual sign and complementarity of the solver's answer.
void ExpectKkt(const QpInstance& qp, const DenseQp& solver, const Eigen::VectorXd& x, double tol) {
  const int n = static_cast<int>(x.size());
  const int m = static_cast<int>(qp.A.rows());
  const Eigen::VectorXd& lam_b = solver.lambda_bounds();
  const Eigen::VectorXd lam_a = solver.lambda_general().head(m);
  const Eigen::VectorXd stationarity = qp.H * x + qp.g - lam_b - qp.A.transpose() * lam_a;
  const double scale = 1.0 + qp.g.lpNorm<Eigen::Infinity>() + (qp.H * x).lpNorm<Eigen::Infinity>();
  EXPECT_LT(stationarity.lpNorm<Eigen::Infinity>(), tol * scale);
  for (int j = 0; j < n; ++j) {
    EXPECT_GE(x(j), qp.lb(j) - tol);
    EXPECT_LE(x(j), qp.ub(j) + tol);
    if (lam_b(j) > 0.0) {
      EXPECT_NEAR(x(j), qp.lb(j), tol);
    }
    if (lam_b(j) < 0.0) {
      EXPECT_NEAR(x(j), qp.ub(j), tol);
    }
  }
  const Eigen::VectorXd ax = qp.A * x;
  for (int k = 0; k < m; ++k) {
    const double row_tol = tol * (1.0 + qp.A.row(k).norm());
    EXPECT_GE(ax(k), qp.lbA(k) - row_tol);
    EXPECT_LE(ax(k), qp.ubA(k) + row_tol);
    if (lam_a(k) > 0.0) {
      EXPECT_NEAR(ax(k), qp.lbA(k), row_tol);
    }
    if (lam_a(k) < 0.0) {
      EXPECT_NEAR(ax(k), qp.ubA(k), row_tol);
    }
  }
}

TEST(DenseQp, UnconstrainedMinimiserIsMinusHinvG) {
  std::mt19937 rng(1);
  QpInstance qp = RandomInstance(6, 0, &rng);
  qp.lb.setConstant(-kInf);
  qp.ub.setConstant(kInf);
  DenseQp solver(6, 0);
  ASSERT_TRUE(solver.Factorize(qp.H));
  Eigen::VectorXd x(6);
  const QpSummary s = solver.Solve(qp.g, qp.lb, qp.ub, qp.A, qp.lbA, qp.ubA, x);
  ASSERT_EQ(s.status, QpStatus::kSolved);
  const Eigen::VectorXd expected = -qp.H.ldlt().solve(qp.g);
  EXPECT_LT((x - expected).norm(), 1e-9 * (1.0 + expected.norm()));
  EXPECT_EQ(s.iterations, 0);
  EXPECT_NEAR(s.objective, Objective(qp, expected), 1e-9 * (1.0 + std::abs(s.objective)));
}

TEST(DenseQp, MatchesBruteForceOnSmallInstances) {
  std::mt19937 rng(7);
  int solved = 0;
  int infeasible = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 2 + trial % 3;  // 2..4 variables
    const int m = trial % 4;      // 0..3 general rows
    const QpInstance qp = RandomInstance(n, m, &rng, 1e2, 0.25);
    Eigen::VectorXd x_ref(n);
    const bool feasible = BruteForce(qp, &x_ref);
    DenseQp solver(n, 3);
    ASSERT_TRUE(solver.Factorize(qp.H));
    Eigen::VectorXd x(n);
    const QpSummary s = solver.Solve(qp.g, qp.lb, qp.ub, qp.A, qp.lbA, qp.ubA, x);
    if (feasible) {
      ASSERT_EQ(s.status, QpStatus::kSolved) << "trial " << trial;
      EXPECT_LT((x - x_ref).norm(), 1e-7 * (1.0 + x_ref.norm())) << "trial " << trial;
      EXPECT_NEAR(s.objective, Objective(qp, x_ref), 1e-7 * (1.0 + std::abs(s.objective)));
      ExpectKkt(qp, solver, x, 1e-8);
      ++solved;
    } else {
      EXPECT_EQ(s.status, QpStatus::kInfeasible) << "trial " << trial;
      ++infeasible;
    }
  }
  // The generator must exercise both outcomes.
  EXPECT_GT(solved, 150);
  EXPECT_GT(infeasible, 5);
}

TEST(DenseQp, KktOnNmpcSizedIllConditionedInstances) {
  std::mt19937 rng(11);
  DenseQp solver(80, 60);
  for (int trial = 0; trial < 20; ++trial) {
    QpInstance qp = RandomInstance(80, 20 + trial, &rng, 1e7, 0.0);
    // Keep general rows feasible around a known point so the instance is solvable.
    const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(80);
    for (int k = 0; k < qp.A.rows(); ++k) {
      const double ax = qp.A.row(k).dot(x0);
      qp.lbA(k) = std::min(qp.lbA(k), ax - 0.1);
      qp.ubA(k) = std::max(qp.ubA(k), ax + 0.1);
    }
    // A few equality rows through x0.
    for (int k = 0; k < 5; ++k) qp.lbA(k) = qp.ubA(k) = qp.A.row(k).dot(x0);
    ASSERT_TRUE(solver.Factorize(qp.H));
    Eigen::VectorXd x(80);
    const QpSummary s = solver.Solve(qp.g, qp.lb, qp.ub, qp.A, qp.lbA, qp.ubA, x);
    ASSERT_EQ(s.status, QpStatus::kSolved) << "trial " << trial << ": " << s.message;
    EXPECT_GT(s.num_active_bounds + s.num_active_general, 5);
    ExpectKkt(qp, solver, x, 1e-7);
  }
}

TEST(DenseQp, DetectsInfeasibleBoundsAndRows) {
  // x1 + x2 >= 3 with x in [0, 1]^2.
  Eigen::MatrixXd H = Eigen::MatrixXd::Identity(2, 2);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(2);
  Eigen::VectorXd lb = Eigen::VectorXd::Zero(2), ub = Eigen::VectorXd::Ones(2);
  Eigen::MatrixXd A(1, 2);
  A << 1.0, 1.0;
  Eigen::VectorXd lbA(1), ubA(1);
  lbA << 3.0;
  ubA << kInf;
  DenseQp solver(2, 2);
  ASSERT_TRUE(solver.Factorize(H));
  Eigen::VectorXd x(2);
  EXPECT_EQ(solver.Solve(g, lb, ub, A, lbA, ubA, x).status, QpStatus::kInfeasible);
  EXPECT_TRUE(x.allFinite());
  // Contradicting equalities x1 + x2 = 1 and x1 + x2 = 2.
  Eigen::MatrixXd A2(2, 2);
  A2 << 1.0, 1.0, 1.0, 1.0;
  Eigen::VectorXd l2(2), u2(2);
  l2 << 1.0, 2.0;
  u2 = l2;
  lb.setConstant(-10.0);
  ub.setConstant(10.0);
  EXPECT_EQ(solver.Solve(g, lb, ub, A2, l2, u2, x).status, QpStatus::kInfeasible);
  // The same equality twice is redundant, not infeasible: minimiser of |x|^2 on x1 + x2 = 1.
  l2 << 1.0, 1.0;
  u2 = l2;
  const QpSummary s = solver.Solve(g, lb, ub, A2, l2, u2, x);
  ASSERT_EQ(s.status, QpStatus::kSolved);
  EXPECT_NEAR(x(0), 0.5, 1e-12);
  EXPECT_NEAR(x(1), 0.5, 1e-12);
  // lb > ub.
  lb << 1.0, 0.0;
  ub << 0.0, 1.0;
  EXPECT_EQ(solver.Solve(g, lb, ub, A2.topRows(0), l2.head(0), u2.head(0), x).status, QpStatus::kInfeasible);
}

TEST(DenseQp, ClosedFormBoxProjectionForDiagonalHessian) {
  // With H diagonal the box-constrained minimiser is the clipped unconstrained one.
  Eigen::VectorXd h(5), g(5);
  h << 1.0, 1e4, 0.1, 3.0, 8000.0;
  g << -5.0, 2e4, 0.01, 0.0, -1.0;
  const Eigen::MatrixXd H = h.asDiagonal();
  Eigen::VectorXd lb = Eigen::VectorXd::Constant(5, -1.0), ub = Eigen::VectorXd::Constant(5, 1.0);
  DenseQp solver(5, 0);
  ASSERT_TRUE(solver.Factorize(H));
  Eigen::VectorXd x(5);
  Eigen::MatrixXd A(0, 5);
  Eigen::VectorXd e(0);
  const QpSummary s = solver.Solve(g, lb, ub, A, e, e, x);
  ASSERT_EQ(s.status, QpStatus::kSolved);
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(x(i), std::clamp(-g(i) / h(i), -1.0, 1.0), 1e-12);
  EXPECT_EQ(s.num_active_bounds, 2);
}

TEST(DenseQp, RejectsIndefiniteOrNonFiniteHessianAndData) {
  DenseQp solver(2, 0);
  Eigen::MatrixXd H(2, 2);
  H << 1.0, 2.0, 2.0, 1.0;  // eigenvalues 3, -1
  EXPECT_FALSE(solver.Factorize(H));
  Eigen::VectorXd x(2), g = Eigen::VectorXd::Zero(2), lb = -Eigen::VectorXd::Ones(2), ub = Eigen::VectorXd::Ones(2);
  Eigen::MatrixXd A(0, 2);
  Eigen::VectorXd e(0);
  EXPECT_EQ(solver.Solve(g, lb, ub, A, e, e, x).status, QpStatus::kNotFactorized);
  H << 1.0, std::nan(""), std::nan(""), 1.0;
  EXPECT_FALSE(solver.Factorize(H));
  ASSERT_TRUE(solver.Factorize(Eigen::MatrixXd::Identity(2, 2)));
  g(0) = std::nan("");
  EXPECT_EQ(solver.Solve(g, lb, ub, A, e, e, x).status, QpStatus::kNumericalError);
  EXPECT_TRUE(x.allFinite());
}

TEST(DenseQpOptions, IsValidNamesTheField) {
  DenseQpOptions options;
  std::string error;
  EXPECT_TRUE(options.IsValid(&error));
  options.max_iterations = 0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("max_iterations"), std::string::npos);
}

}  // namespace
}  // namespace nmpc
}  // namespace tabv
