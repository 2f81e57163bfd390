// MINCO s = 3 (paper eqs. 17-19): banded linear map c = M(q, T) and its adjoint gradient.
#include "tabv/planner/minco.hpp"

#include <algorithm>
#include <cmath>

namespace tabv::planner {

// ---- BandedSystem -------------------------------------------------------------------------------

void BandedSystem::resize(int n, int bw) {
  n_ = n;
  bw_ = bw;
  data_.assign(static_cast<std::size_t>((2 * bw + 1) * n), 0.0);
}

void BandedSystem::set_zero() { std::fill(data_.begin(), data_.end(), 0.0); }

void BandedSystem::factorize() {
  BandedSystem& A = *this;
  for (int k = 0; k < n_; ++k) {
    const int last = std::min(k + bw_, n_ - 1);
    const double pivot = A(k, k);
    for (int i = k + 1; i <= last; ++i) {
      const double l = A(i, k) / pivot;
      A(i, k) = l;
      if (l == 0.0) continue;
      for (int j = k + 1; j <= last; ++j) A(i, j) -= l * A(k, j);
    }
  }
}

void BandedSystem::solve(Eigen::MatrixXd* b) const {
  const BandedSystem& A = *this;
  Eigen::MatrixXd& x = *b;
  for (int i = 0; i < n_; ++i) {  // L y = b (unit diagonal)
    for (int j = std::max(0, i - bw_); j < i; ++j) x.row(i) -= A(i, j) * x.row(j);
  }
  for (int i = n_ - 1; i >= 0; --i) {  // U x = y
    for (int j = i + 1; j <= std::min(i + bw_, n_ - 1); ++j) x.row(i) -= A(i, j) * x.row(j);
    x.row(i) /= A(i, i);
  }
}

void BandedSystem::solve_transposed(Eigen::MatrixXd* b) const {
  const BandedSystem& A = *this;
  Eigen::MatrixXd& x = *b;
  for (int i = 0; i < n_; ++i) {  // U^T z = b
    for (int j = std::max(0, i - bw_); j < i; ++j) x.row(i) -= A(j, i) * x.row(j);
    x.row(i) /= A(i, i);
  }
  for (int i = n_ - 1; i >= 0; --i) {  // L^T x = z
    for (int j = i + 1; j <= std::min(i + bw_, n_ - 1); ++j) x.row(i) -= A(j, i) * x.row(j);
  }
}

// ---- basis ----------------------------------------------------------------------------------------

Eigen::Matrix<double, 6, 1> basis_derivative(int k, double t) {
  Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
  for (int n = k; n < 6; ++n) {
    double factor = 1.0;  // n (n-1) ... (n-k+1)
    for (int r = 0; r < k; ++r) factor *= static_cast<double>(n - r);
    b[n] = factor * std::pow(t, n - k);
  }
  return b;
}

// ---- MincoS3 --------------------------------------------------------------------------------------

void MincoS3::set_conditions(const Pva& head, const Pva& tail, int num_pieces) {
  m_ = num_pieces;
  head_ = head;
  tail_ = tail;
  A_.resize(6 * m_, 6);
  b_.resize(6 * m_, 3);
  c_.resize(6 * m_, 3);
  T_.resize(m_);
}

void MincoS3::set_parameters(const Eigen::Matrix3Xd& q, const Eigen::VectorXd& T) {
  T_ = T;
  A_.set_zero();
  b_.setZero();
  // Head: c0 = p0, c1 = v0, 2 c2 = a0.
  A_(0, 0) = 1.0;
  A_(1, 1) = 1.0;
  A_(2, 2) = 2.0;
  b_.row(0) = head_.col(0).transpose();
  b_.row(1) = head_.col(1).transpose();
  b_.row(2) = head_.col(2).transpose();
  for (int i = 0; i + 1 < m_; ++i) {
    const double t1 = T_[i], t2 = t1 * t1, t3 = t2 * t1, t4 = t3 * t1, t5 = t4 * t1;
    const int r = 6 * i + 3;  // first row of junction i
    const int c = 6 * i;      // first column of piece i
    // Jerk continuity: p_i'''(T) - p_{i+1}'''(0) = 0.
    A_(r, c + 3) = 6.0;
    A_(r, c + 4) = 24.0 * t1;
    A_(r, c + 5) = 60.0 * t2;
    A_(r, c + 9) = -6.0;
    // Snap continuity.
    A_(r + 1, c + 4) = 24.0;
    A_(r + 1, c + 5) = 120.0 * t1;
    A_(r + 1, c + 10) = -24.0;
    // Waypoint: p_i(T) = q_i.
    A_(r + 2, c + 0) = 1.0;
    A_(r + 2, c + 1) = t1;
    A_(r + 2, c + 2) = t2;
    A_(r + 2, c + 3) = t3;
    A_(r + 2, c + 4) = t4;
    A_(r + 2, c + 5) = t5;
    b_.row(r + 2) = q.col(i).transpose();
    // Position continuity.
    A_(r + 3, c + 0) = 1.0;
    A_(r + 3, c + 1) = t1;
    A_(r + 3, c + 2) = t2;
    A_(r + 3, c + 3) = t3;
    A_(r + 3, c + 4) = t4;
    A_(r + 3, c + 5) = t5;
    A_(r + 3, c + 6) = -1.0;
    // Velocity continuity.
    A_(r + 4, c + 1) = 1.0;
    A_(r + 4, c + 2) = 2.0 * t1;
    A_(r + 4, c + 3) = 3.0 * t2;
    A_(r + 4, c + 4) = 4.0 * t3;
    A_(r + 4, c + 5) = 5.0 * t4;
    A_(r + 4, c + 7) = -1.0;
    // Acceleration continuity.
    A_(r + 5, c + 2) = 2.0;
    A_(r + 5, c + 3) = 6.0 * t1;
    A_(r + 5, c + 4) = 12.0 * t2;
    A_(r + 5, c + 5) = 20.0 * t3;
    A_(r + 5, c + 8) = -2.0;
  }
  // Tail: p_M, p_M', p_M'' at T_M.
  {
    const double t1 = T_[m_ - 1], t2 = t1 * t1, t3 = t2 * t1, t4 = t3 * t1, t5 = t4 * t1;
    const int r = 6 * m_ - 3;
    const int c = 6 * (m_ - 1);
    A_(r, c + 0) = 1.0;
    A_(r, c + 1) = t1;
    A_(r, c + 2) = t2;
    A_(r, c + 3) = t3;
    A_(r, c + 4) = t4;
    A_(r, c + 5) = t5;
    A_(r + 1, c + 1) = 1.0;
    A_(r + 1, c + 2) = 2.0 * t1;
    A_(r + 1, c + 3) = 3.0 * t2;
    A_(r + 1, c + 4) = 4.0 * t3;
    A_(r + 1, c + 5) = 5.0 * t4;
    A_(r + 2, c + 2) = 2.0;
    A_(r + 2, c + 3) = 6.0 * t1;
    A_(r + 2, c + 4) = 12.0 * t2;
    A_(r + 2, c + 5) = 20.0 * t3;
    b_.row(r) = tail_.col(0).transpose();
    b_.row(r + 1) = tail_.col(1).transpose();
    b_.row(r + 2) = tail_.col(2).transpose();
  }
  A_.factorize();
  c_ = b_;
  A_.solve(&c_);
}

Eigen::Vector3d MincoS3::derivative(int piece, int k, double t) const {
  const auto beta = basis_derivative(k, t);
  return c_.block<6, 3>(6 * piece, 0).transpose() * beta;
}

double MincoS3::energy(Eigen::MatrixXd* grad_c, Eigen::VectorXd* grad_T) const {
  double total = 0.0;
  for (int i = 0; i < m_; ++i) {
    const Eigen::RowVector3d c3 = c_.row(6 * i + 3);
    const Eigen::RowVector3d c4 = c_.row(6 * i + 4);
    const Eigen::RowVector3d c5 = c_.row(6 * i + 5);
    const double t1 = T_[i], t2 = t1 * t1, t3 = t2 * t1, t4 = t3 * t1, t5 = t4 * t1;
    // int_0^T ||6 c3 + 24 c4 t + 60 c5 t^2||^2 dt.
    total += 36.0 * c3.squaredNorm() * t1 + 144.0 * c3.dot(c4) * t2 + 192.0 * c4.squaredNorm() * t3 +
             240.0 * c3.dot(c5) * t3 + 720.0 * c4.dot(c5) * t4 + 720.0 * c5.squaredNorm() * t5;
    if (grad_c != nullptr) {
      grad_c->row(6 * i + 3) += 72.0 * c3 * t1 + 144.0 * c4 * t2 + 240.0 * c5 * t3;
      grad_c->row(6 * i + 4) += 144.0 * c3 * t2 + 384.0 * c4 * t3 + 720.0 * c5 * t4;
      grad_c->row(6 * i + 5) += 240.0 * c3 * t3 + 720.0 * c4 * t4 + 1440.0 * c5 * t5;
    }
    if (grad_T != nullptr) {
      // d/dT of the integral is the integrand at T: ||jerk(T)||^2.
      const Eigen::RowVector3d jerk = 6.0 * c3 + 24.0 * c4 * t1 + 60.0 * c5 * t2;
      (*grad_T)[i] += jerk.squaredNorm();
    }
  }
  return total;
}

void MincoS3::propagate_gradient(Eigen::MatrixXd* grad_c, const Eigen::VectorXd& partial_T, Eigen::Matrix3Xd* grad_q,
                                 Eigen::VectorXd* grad_T) const {
  Eigen::MatrixXd& G = *grad_c;
  A_.solve_transposed(&G);  // G = A^{-T} dK/dc
  grad_q->resize(3, m_ - 1);
  for (int i = 0; i + 1 < m_; ++i) grad_q->col(i) = G.row(6 * i + 5).transpose();
  *grad_T = partial_T;
  for (int i = 0; i + 1 < m_; ++i) {
    const double t = T_[i];
    const Eigen::Vector3d vel = derivative(i, 1, t);
    const Eigen::Vector3d acc = derivative(i, 2, t);
    const Eigen::Vector3d jer = derivative(i, 3, t);
    const Eigen::Vector3d snp = derivative(i, 4, t);
    const Eigen::Vector3d crk = derivative(i, 5, t);
    const int r = 6 * i + 3;
    // -G^T (dA/dT_i c): the junction rows differentiated with respect to T_i.
    (*grad_T)[i] -= G.row(r).dot(snp) + G.row(r + 1).dot(crk) + G.row(r + 2).dot(vel) + G.row(r + 3).dot(vel) +
                    G.row(r + 4).dot(acc) + G.row(r + 5).dot(jer);
  }
  {
    const int i = m_ - 1;
    const double t = T_[i];
    const int r = 6 * m_ - 3;
    (*grad_T)[i] -= G.row(r).dot(derivative(i, 1, t)) + G.row(r + 1).dot(derivative(i, 2, t)) +
                    G.row(r + 2).dot(derivative(i, 3, t));
  }
}

// ---- time map -------------------------------------------------------------------------------------

double time_from_tau(double tau) {
  if (tau > 0.0) return (0.5 * tau + 1.0) * tau + 1.0;
  return 1.0 / ((0.5 * tau - 1.0) * tau + 1.0);
}

double tau_from_time(double T) {
  if (T > 1.0) return std::sqrt(2.0 * T - 1.0) - 1.0;
  return 1.0 - std::sqrt(2.0 / T - 1.0);
}

double time_gradient_tau(double tau) {
  if (tau > 0.0) return tau + 1.0;
  const double den = (0.5 * tau - 1.0) * tau + 1.0;
  return (1.0 - tau) / (den * den);
}

}  // namespace tabv::planner
