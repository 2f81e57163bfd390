// MINCO s = 3 against an independent dense solve of the same conditions, and the time map.
#include "tabv/planner/minco.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Dense>

namespace tabv::planner {
namespace {

// d^k/dt^k of t^n.
double PowerDerivative(int n, int k, double t) {
  if (k > n) return 0.0;
  double f = 1.0;
  for (int r = 0; r < k; ++r) f *= n - r;
  return f * std::pow(t, n - k);
}

// Dense system in the obvious order: head (p, v, a), for each junction the waypoint and continuity
// of derivatives 0..4, tail (p, v, a). Solved with a pivoting LU.
Eigen::MatrixXd DenseCoefficients(const Pva& head, const Pva& tail, const Eigen::Matrix3Xd& q,
                                  const Eigen::VectorXd& T) {
  const int m = static_cast<int>(T.size());
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(6 * m, 6 * m);
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(6 * m, 3);
  int row = 0;
  for (int k = 0; k < 3; ++k, ++row) {
    for (int n = 0; n < 6; ++n) A(row, n) = PowerDerivative(n, k, 0.0);
    b.row(row) = head.col(k).transpose();
  }
  for (int i = 0; i + 1 < m; ++i) {
    for (int n = 0; n < 6; ++n) A(row, 6 * i + n) = PowerDerivative(n, 0, T[i]);
    b.row(row++) = q.col(i).transpose();
    for (int k = 0; k < 5; ++k, ++row) {
      for (int n = 0; n < 6; ++n) {
        A(row, 6 * i + n) = PowerDerivative(n, k, T[i]);
        A(row, 6 * (i + 1) + n) = -PowerDerivative(n, k, 0.0);
      }
    }
  }
  for (int k = 0; k < 3; ++k, ++row) {
    for (int n = 0; n < 6; ++n) A(row, 6 * (m - 1) + n) = PowerDerivative(n, k, T[m - 1]);
    b.row(row) = tail.col(k).transpose();
  }
  return A.fullPivLu().solve(b);
}

struct Case {
  Pva head, tail;
  Eigen::Matrix3Xd q;
  Eigen::VectorXd T;
};

Case RandomCase(int m, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-2.0, 2.0), ut(0.3, 2.0);
  Case c;
  c.head = Pva::NullaryExpr([&]() { return u(rng); });
  c.tail = Pva::NullaryExpr([&]() { return u(rng); });
  c.q = Eigen::Matrix3Xd::NullaryExpr(3, m - 1, [&]() { return 3.0 * u(rng); });
  c.T = Eigen::VectorXd::NullaryExpr(m, [&]() { return ut(rng); });
  return c;
}

TEST(MincoTest, CoefficientsMatchDenseSolve) {
  for (int m : {1, 2, 5, 17}) {
    const Case c = RandomCase(m, 10 + m);
    MincoS3 minco;
    minco.set_conditions(c.head, c.tail, m);
    minco.set_parameters(c.q, c.T);
    const Eigen::MatrixXd dense = DenseCoefficients(c.head, c.tail, c.q, c.T);
    const double scale = 1.0 + dense.cwiseAbs().maxCoeff();
    EXPECT_LT((minco.coefficients() - dense).cwiseAbs().maxCoeff(), 1e-9 * scale) << "M = " << m;
  }
}

TEST(MincoTest, SatisfiesConditions) {
  const int m = 6;
  const Case c = RandomCase(m, 3);
  MincoS3 minco;
  minco.set_conditions(c.head, c.tail, m);
  minco.set_parameters(c.q, c.T);
  for (int k = 0; k < 3; ++k) {
    EXPECT_LT((minco.derivative(0, k, 0.0) - c.head.col(k)).norm(), 1e-9);
    EXPECT_LT((minco.derivative(m - 1, k, c.T[m - 1]) - c.tail.col(k)).norm(), 1e-8);
  }
  for (int i = 0; i + 1 < m; ++i) {
    EXPECT_LT((minco.derivative(i, 0, c.T[i]) - c.q.col(i)).norm(), 1e-9);
    for (int k = 0; k < 5; ++k) {
      EXPECT_LT((minco.derivative(i, k, c.T[i]) - minco.derivative(i + 1, k, 0.0)).norm(), 1e-7)
          << "junction " << i << " derivative " << k;
    }
  }
}

// A single piece from rest to rest over distance D in time T is the textbook minimum-jerk profile
// p(t) = D (10 s^3 - 15 s^4 + 6 s^5), s = t / T.
TEST(MincoTest, SinglePieceIsClosedFormMinimumJerk) {
  const double D = 3.0, T = 2.0;
  Pva head = Pva::Zero(), tail = Pva::Zero();
  tail(0, 0) = D;
  MincoS3 minco;
  minco.set_conditions(head, tail, 1);
  minco.set_parameters(Eigen::Matrix3Xd(3, 0), Eigen::VectorXd::Constant(1, T));
  for (double t = 0.0; t <= T; t += 0.1) {
    const double s = t / T;
    EXPECT_NEAR(minco.derivative(0, 0, t).x(), D * (10 * std::pow(s, 3) - 15 * std::pow(s, 4) + 6 * std::pow(s, 5)),
                1e-12);
  }
  // Energy of that profile: int (D/T^3 (60 - 360 s + 360 s^2))^2 dt = 720 D^2 / T^5.
  EXPECT_NEAR(minco.energy(nullptr, nullptr), 720.0 * D * D / std::pow(T, 5), 1e-9);
}

// A zero-cost-free check of the adjoint: the gradient of the jerk energy against central differences.
TEST(MincoTest, EnergyGradientMatchesFiniteDifferences) {
  const int m = 5;
  const Case c = RandomCase(m, 7);
  MincoS3 minco;
  minco.set_conditions(c.head, c.tail, m);
  auto energy = [&](const Eigen::Matrix3Xd& q, const Eigen::VectorXd& T) {
    minco.set_parameters(q, T);
    return minco.energy(nullptr, nullptr);
  };
  minco.set_parameters(c.q, c.T);
  Eigen::MatrixXd gc = Eigen::MatrixXd::Zero(6 * m, 3);
  Eigen::VectorXd gT = Eigen::VectorXd::Zero(m);
  minco.energy(&gc, &gT);
  Eigen::Matrix3Xd grad_q;
  Eigen::VectorXd grad_T;
  minco.propagate_gradient(&gc, gT, &grad_q, &grad_T);
  const double h = 1e-6;
  for (int i = 0; i < m - 1; ++i) {
    for (int d = 0; d < 3; ++d) {
      Eigen::Matrix3Xd qp = c.q, qm = c.q;
      qp(d, i) += h;
      qm(d, i) -= h;
      const double fd = (energy(qp, c.T) - energy(qm, c.T)) / (2 * h);
      EXPECT_NEAR(grad_q(d, i), fd, 1e-5 * (1.0 + std::abs(fd)));
    }
  }
  for (int i = 0; i < m; ++i) {
    Eigen::VectorXd Tp = c.T, Tm = c.T;
    Tp[i] += h;
    Tm[i] -= h;
    const double fd = (energy(c.q, Tp) - energy(c.q, Tm)) / (2 * h);
    EXPECT_NEAR(grad_T[i], fd, 1e-5 * (1.0 + std::abs(fd)));
  }
}

TEST(MincoTest, TimeMapIsInvertibleAndDifferentiable) {
  for (double tau = -5.0; tau <= 5.0; tau += 0.37) {
    const double T = time_from_tau(tau);
    EXPECT_GT(T, 0.0);
    EXPECT_NEAR(tau_from_time(T), tau, 1e-9);
    const double h = 1e-6;
    EXPECT_NEAR(time_gradient_tau(tau), (time_from_tau(tau + h) - time_from_tau(tau - h)) / (2 * h), 1e-6);
  }
  EXPECT_DOUBLE_EQ(time_from_tau(0.0), 1.0);
}

}  // namespace
}  // namespace tabv::planner
