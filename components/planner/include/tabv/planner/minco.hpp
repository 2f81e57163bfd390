#pragma once
/// @file
/// MINCO with s = 3 (minimum jerk, paper eqs. 17-19; Wang et al., "Geometrically constrained
/// trajectory optimization for multicopters", T-RO 2022) and the time diffeomorphism used to make the
/// durations unconstrained.
///
/// An M-piece trajectory p(t) = p_i(t - t_{i-1}), p_i(t) = c_i^T beta(t), beta(t) = [1, t, ..., t^5]^T
/// (eqs. 18-19), is the unique minimum-jerk curve through the inner waypoints q_1..q_{M-1} with
/// durations T_1..T_M and fixed head and tail position, velocity and acceleration. Its coefficients
/// c = M(q, T) (eq. 17) solve one linear system A(T) c = b(q) of size 6M with a band of 6 below and
/// 6 above the diagonal. Row layout (per column of b, i.e. per axis x, y, z):
///   rows 0..2           head: p_1(0) = p0, p_1'(0) = v0, p_1''(0) = a0
///   rows 6i+3 .. 6i+8   junction i (between pieces i and i+1, 0-based i = 0..M-2):
///                       jerk and snap continuity, p_i(T_i) = q_i, then position, velocity and
///                       acceleration continuity
///   rows 6M-3 .. 6M-1   tail: p_M(T_M) = pf, p_M'(T_M) = vf, p_M''(T_M) = af
/// The band is factorised once (LU without pivoting: the system is well conditioned for positive
/// durations, as in the MINCO paper) and reused by the adjoint gradient:
///   G = A^{-T} dK/dc,  dK/dq_i = G.row(6i+5),  dK/dT_i = dK/dT_i|explicit - G^T (dA/dT_i c),
/// which costs O(M) per evaluation.

#include <vector>

#include <Eigen/Core>

namespace tabv::planner {

/// Square band matrix with lower and upper bandwidth `bw` and an in-place LU without pivoting.
class BandedSystem {
 public:
  void resize(int n, int bw);
  void set_zero();
  int size() const { return n_; }
  /// Element (i, j); |i - j| <= bw.
  double& operator()(int i, int j) { return data_[static_cast<std::size_t>((i - j + bw_) * n_ + j)]; }
  double operator()(int i, int j) const { return data_[static_cast<std::size_t>((i - j + bw_) * n_ + j)]; }
  /// LU in place (Doolittle, unit lower triangle), O(n bw^2).
  void factorize();
  /// Solves A X = B in place after factorize().
  void solve(Eigen::MatrixXd* b) const;
  /// Solves A^T X = B in place after factorize().
  void solve_transposed(Eigen::MatrixXd* b) const;

 private:
  int n_ = 0;
  int bw_ = 0;
  std::vector<double> data_;
};

/// Head or tail state of a MINCO trajectory: position, velocity, acceleration (columns).
using Pva = Eigen::Matrix3d;

/// MINCO s = 3 for 3-D trajectories. Workspace is sized by set_conditions(); set_parameters() does
/// not allocate after that for the same number of pieces.
class MincoS3 {
 public:
  /// Head and tail [p v a] and the number of pieces M >= 1.
  void set_conditions(const Pva& head, const Pva& tail, int num_pieces);
  /// q: 3 x (M-1) inner waypoints, T: M durations > 0. Builds A, factorises, solves for c.
  void set_parameters(const Eigen::Matrix3Xd& q, const Eigen::VectorXd& T);

  int num_pieces() const { return m_; }
  /// 6M x 3, rows 6i..6i+5 = coefficients of t^0..t^5 of piece i (ascending powers).
  const Eigen::MatrixXd& coefficients() const { return c_; }
  const Eigen::VectorXd& durations() const { return T_; }

  /// Jerk energy sum_i int_0^T_i ||p_i'''(t)||^2 dt and, when the pointers are not null, its partial
  /// derivatives with respect to c (added to *grad_c, 6M x 3) and T (added to *grad_T).
  double energy(Eigen::MatrixXd* grad_c, Eigen::VectorXd* grad_T) const;

  /// Adjoint step: from the partials of a cost K with respect to c (6M x 3) and T (explicit, M),
  /// the total gradients with respect to q (3 x (M-1)) and T (M). grad_c is overwritten (it becomes G).
  void propagate_gradient(Eigen::MatrixXd* grad_c, const Eigen::VectorXd& partial_T, Eigen::Matrix3Xd* grad_q,
                          Eigen::VectorXd* grad_T) const;

  /// Derivative k (0..5) of piece i at local time t.
  Eigen::Vector3d derivative(int piece, int k, double t) const;

 private:
  int m_ = 0;
  Pva head_ = Pva::Zero();
  Pva tail_ = Pva::Zero();
  Eigen::VectorXd T_;
  BandedSystem A_;
  Eigen::MatrixXd b_;
  Eigen::MatrixXd c_;
};

/// Basis beta^(k)(t): entry n is d^k/dt^k t^n, n = 0..5.
Eigen::Matrix<double, 6, 1> basis_derivative(int k, double t);

/// Time diffeomorphism R -> R_{>0} (GCOPTER's map): T = tau^2/2 + tau + 1 for tau > 0,
/// T = 1 / (tau^2/2 - tau + 1) otherwise. C^1, strictly increasing, onto (0, inf).
double time_from_tau(double tau);
/// Inverse of time_from_tau() (T > 0).
double tau_from_time(double T);
/// dT/dtau.
double time_gradient_tau(double tau);

}  // namespace tabv::planner
