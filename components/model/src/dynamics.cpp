// Unified bimodal dynamics, paper eqs. 1-6, with the terrestrial contact reactions solved in closed form
// (derivation in dynamics.hpp), RK4 and analytic Jacobians.
#include "tabv/model/dynamics.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

namespace tabv::model {
namespace {

constexpr int kNz = kNx + kNu;    // Jacobian columns: [x (0..12), u (13..16)]
constexpr int kColT = kNx;        // column of T
constexpr int kColTau = kNx + 1;  // columns of tau_B

using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Mat3 = Eigen::Matrix3d;
using Mat34 = Eigen::Matrix<double, 3, 4>;
using Row = Eigen::Matrix<double, 1, kNz>;
using FullJacobian = Eigen::Matrix<double, kNx, kNz>;

Mat3 Skew(const Vec3& v) {
  Mat3 s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

// R(q) v with the homogeneous quadratic formula (R(c q) = c^2 R(q)): (w^2 - |u|^2) v + 2 (u.v) u + 2 w u x v.
Vec3 Rot(const Vec4& q, const Vec3& v) {
  const double w = q[0];
  const Vec3 u = q.tail<3>();
  return (w * w - u.squaredNorm()) * v + 2.0 * u.dot(v) * u + 2.0 * w * u.cross(v);
}
// d(R(q) v)/dq, 3x4.
Mat34 RotDq(const Vec4& q, const Vec3& v) {
  const double w = q[0];
  const Vec3 u = q.tail<3>();
  Mat34 d;
  d.col(0) = 2.0 * w * v + 2.0 * u.cross(v);
  d.rightCols<3>() =
      -2.0 * v * u.transpose() + 2.0 * u.dot(v) * Mat3::Identity() + 2.0 * u * v.transpose() - 2.0 * w * Skew(v);
  return d;
}
// R(q)^T v and its derivative.
Vec3 RotT(const Vec4& q, const Vec3& v) {
  const double w = q[0];
  const Vec3 u = q.tail<3>();
  return (w * w - u.squaredNorm()) * v + 2.0 * u.dot(v) * u - 2.0 * w * u.cross(v);
}
Mat34 RotTDq(const Vec4& q, const Vec3& v) {
  const double w = q[0];
  const Vec3 u = q.tail<3>();
  Mat34 d;
  d.col(0) = 2.0 * w * v - 2.0 * u.cross(v);
  d.rightCols<3>() =
      -2.0 * v * u.transpose() + 2.0 * u.dot(v) * Mat3::Identity() + 2.0 * u * v.transpose() + 2.0 * w * Skew(v);
  return d;
}
Mat3 RotMatrix(const Vec4& q) {
  Mat3 r;
  r.col(0) = Rot(q, Vec3::UnitX());
  r.col(1) = Rot(q, Vec3::UnitY());
  r.col(2) = Rot(q, Vec3::UnitZ());
  return r;
}

using Constants = DynamicsConstants;

// f(x, u) and optionally its Jacobian d f / d[x, u] (13 x 17) and the terrestrial contact reactions.
// The contact reactions are computed when mode is terrestrial or contact != nullptr.
void Evaluate(const Constants& c, const State& x, const Input& u, Mode mode, State* xdot, FullJacobian* jac,
              ContactForces* contact) {
  const Vec3 e2 = Vec3::UnitY();
  const Vec3 e3 = Vec3::UnitZ();
  const Vec3 p = x.segment<3>(kPos);
  const Vec4 q = x.segment<4>(kQuat);
  const Vec3 v = x.segment<3>(kVel);
  const Vec3 w = x.segment<3>(kOmega);
  const double T = u[kThrust];
  const Vec3 tau = u.segment<3>(kTorque);
  const double qw = q[0];
  const Vec3 qv = q.tail<3>();

  // Free-flight part, eqs. 1-2 (eq. 6a with F_n = 0).
  const Vec3 z_B = Rot(q, e3);
  Vec3 a0 = (T / c.m) * z_B;
  a0.z() -= c.g;
  const Vec3 Jw = c.J.cwiseProduct(w);
  const Vec3 wdot0 = c.J_inv.cwiseProduct(tau - w.cross(Jw));

  State& f = *xdot;
  f.segment<3>(kPos) = v;
  f[kQuat] = -0.5 * qv.dot(w);  // q_dot = 1/2 q o [0, w]
  f.segment<3>(kQuat + 1) = 0.5 * (qw * w + qv.cross(w));
  f.segment<3>(kVel) = a0;
  f.segment<3>(kOmega) = wdot0;

  Mat34 dzB_dq;
  if (jac != nullptr) {
    FullJacobian& J = *jac;
    J.setZero();
    J.block<3, 3>(kPos, kVel).setIdentity();
    J.block<1, 3>(kQuat, kQuat + 1) = -0.5 * w.transpose();
    J.block<3, 1>(kQuat + 1, kQuat) = 0.5 * w;
    J.block<3, 3>(kQuat + 1, kQuat + 1) = -0.5 * Skew(w);
    J.block<1, 3>(kQuat, kOmega) = -0.5 * qv.transpose();
    J.block<3, 3>(kQuat + 1, kOmega) = 0.5 * (qw * Mat3::Identity() + Skew(qv));
    dzB_dq = RotDq(q, e3);
    J.block<3, 4>(kVel, kQuat) = (T / c.m) * dzB_dq;
    J.block<3, 1>(kVel, kColT) = z_B / c.m;
    J.block<3, 3>(kOmega, kOmega) = c.J_inv.asDiagonal() * (Skew(Jw) - Skew(w) * c.J.asDiagonal());
    J.block<3, 3>(kOmega, kColTau) = c.J_inv.asDiagonal();
  }
  const bool terrestrial = mode == Mode::kTerrestrial;
  if (!terrestrial && contact == nullptr) return;

  // Terrestrial reactions: F_n along e3, F_l along y_B, roll couple tau_r along n_B (see the header).
  const Vec3 y_B = Rot(q, e2);
  const double s = y_B.z();               // c3, e3 . y_B
  const Vec3 w_x_e2(-w.z(), 0.0, w.x());  // w x e2
  const Vec3 g2 = Rot(q, w_x_e2);         // y_B_dot = R (w x e2)
  const double c1 = p.z() - c.h_c;
  const double c2 = v.dot(y_B);
  const double b1 = -2.0 * c.k * v.z() - c.k * c.k * c1;
  const double b2 = -v.dot(g2) - c.k * c2;
  const double d1 = b1 - a0.z();
  const double d2 = b2 - a0.dot(y_B);
  const double D = 1.0 - s * s;
  const double lambda_n = (d1 - s * d2) / D;  // F_n / m
  const double lambda_l = (d2 - s * d1) / D;  // F_l / m

  const Vec3 r3 = RotT(q, e3);         // z_W in B
  const Vec3 n(r3.z(), 0.0, -r3.x());  // e2 x r3
  const double c3dot = g2.z();
  const Vec3 w2 = w * w.y() - e2 * w.squaredNorm();  // w x (w x e2)
  const double b3 = -r3.dot(w2) - 2.0 * c.k * c3dot - c.k * c.k * s;
  const Vec3 Minv_n = c.J_inv.cwiseProduct(n);
  const double Dr = n.dot(Minv_n);
  const double lambda_r = (b3 - n.dot(wdot0)) / Dr;

  if (contact != nullptr) {
    contact->normal_force_N = c.m * lambda_n;
    contact->lateral_force_N = c.m * lambda_l;
    contact->roll_torque_Nm = lambda_r;
  }
  if (!terrestrial) return;

  f.segment<3>(kVel) += lambda_n * e3 + lambda_l * y_B;
  f.segment<3>(kOmega) += lambda_r * Minv_n;
  if (jac == nullptr) return;

  FullJacobian& J = *jac;
  const Mat34 dyB_dq = RotDq(q, e2);
  const Mat34 dg2_dq = RotDq(q, w_x_e2);
  const Mat3 dg2_dw = -RotMatrix(q) * Skew(e2);  // w x e2 = -[e2]x w

  Row gs = Row::Zero();
  gs.segment<4>(kQuat) = dyB_dq.row(2);

  Row gd1 = Row::Zero();
  gd1[kPos + 2] = -c.k * c.k;
  gd1[kVel + 2] = -2.0 * c.k;
  gd1.segment<4>(kQuat) = -(T / c.m) * dzB_dq.row(2);
  gd1[kColT] = -z_B.z() / c.m;

  Row gd2 = Row::Zero();
  gd2.segment<3>(kVel) = -g2.transpose() - c.k * y_B.transpose();
  gd2.segment<4>(kQuat) = -v.transpose() * dg2_dq - c.k * v.transpose() * dyB_dq -
                          ((T / c.m) * (y_B.transpose() * dzB_dq + z_B.transpose() * dyB_dq) - c.g * dyB_dq.row(2));
  gd2.segment<3>(kOmega) = -v.transpose() * dg2_dw;
  gd2[kColT] = -z_B.dot(y_B) / c.m;

  const Row g_ln = (gd1 - s * gd2 - d2 * gs + 2.0 * s * lambda_n * gs) / D;
  const Row g_ll = (gd2 - s * gd1 - d1 * gs + 2.0 * s * lambda_l * gs) / D;
  J.block<3, kNz>(kVel, 0) += e3 * g_ln + y_B * g_ll;
  J.block<3, 4>(kVel, kQuat) += lambda_l * dyB_dq;

  // Roll reaction.
  const Mat34 dr3_dq = RotTDq(q, e3);
  Mat34 dn_dq;
  dn_dq.row(0) = dr3_dq.row(2);
  dn_dq.row(1).setZero();
  dn_dq.row(2) = -dr3_dq.row(0);
  const Mat3 dw2_dw = w.y() * Mat3::Identity() + w * e2.transpose() - 2.0 * e2 * w.transpose();

  Row gb3 = Row::Zero();
  gb3.segment<4>(kQuat) = -w2.transpose() * dr3_dq - 2.0 * c.k * dg2_dq.row(2) - c.k * c.k * dyB_dq.row(2);
  gb3.segment<3>(kOmega) = -r3.transpose() * dw2_dw - 2.0 * c.k * dg2_dw.row(2);

  // Gradient of n . wdot0: wdot0 depends on (w, tau), n on q; rows kOmega of J still hold d wdot0.
  Row g_nw = n.transpose() * J.block<3, kNz>(kOmega, 0);
  g_nw.segment<4>(kQuat) += wdot0.transpose() * dn_dq;
  Row gDr = Row::Zero();
  gDr.segment<4>(kQuat) = 2.0 * Minv_n.transpose() * dn_dq;

  const Row g_lr = (gb3 - g_nw - lambda_r * gDr) / Dr;
  J.block<3, kNz>(kOmega, 0) += Minv_n * g_lr;
  J.block<3, 4>(kOmega, kQuat) += lambda_r * (c.J_inv.asDiagonal() * dn_dq);
}

// (lazyProduct: coefficient-wise products; Eigen would otherwise use its blocked GEMM for these sizes,
// whose packing overhead dominates at 3..4 x 11 x 15.)
// out = d k / d[x, u] for a stage with f-Jacobian jac at a point whose sensitivity is S (13 x 17):
// out = jac_x * S + [0 jac_u], using the sparsity of jac_x: p rows are the identity on v; q rows
// depend on q and w; in aerial mode v rows depend on q only and w rows on w only, in terrestrial
// mode v rows on p_z, q, v, w and w rows on q, w. f never depends on p_x, p_y (nor on p_z in the air),
// so those columns of S stay unit columns and the same columns of out stay zero (set by the caller).
template <bool kTerrestrial>
void ChainStage(const FullJacobian& jac, const FullJacobian& S, FullJacobian* out) {
  constexpr int c0 = kTerrestrial ? 2 : 3;  // first column that can be non-zero
  constexpr int nc = kNz - c0;
  FullJacobian& o = *out;
  o.block<3, nc>(kPos, c0) = S.block<3, nc>(kVel, c0);
  o.block<4, nc>(kQuat, c0).noalias() = jac.block<4, 4>(kQuat, kQuat).lazyProduct(S.block<4, nc>(kQuat, c0));
  o.block<4, nc>(kQuat, c0).noalias() += jac.block<4, 3>(kQuat, kOmega).lazyProduct(S.block<3, nc>(kOmega, c0));
  if (kTerrestrial) {
    o.block<3, nc>(kVel, c0).noalias() = jac.block<3, kNx - 2>(kVel, 2).lazyProduct(S.block<kNx - 2, nc>(2, c0));
  } else {
    o.block<3, nc>(kVel, c0).noalias() = jac.block<3, 4>(kVel, kQuat).lazyProduct(S.block<4, nc>(kQuat, c0));
  }
  o.block<3, nc>(kOmega, c0).noalias() = jac.block<3, 4>(kOmega, kQuat).lazyProduct(S.block<4, nc>(kQuat, c0));
  o.block<3, nc>(kOmega, c0).noalias() += jac.block<3, 3>(kOmega, kOmega).lazyProduct(S.block<3, nc>(kOmega, c0));
  o.rightCols<kNu>() += jac.rightCols<kNu>();
}

}  // namespace

const char* ToString(Mode mode) { return mode == Mode::kTerrestrial ? "terrestrial" : "aerial"; }

double yaw_rad_of_quaternion(double qw, double qx, double qy, double qz) {
  // x_B = R e1; its ground-plane direction is (R_00, R_10).
  return std::atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz));
}

bool DynamicsParams::IsValid(std::string* error) const {
  if (!std::isfinite(constraint_stabilization_rate_radps) || constraint_stabilization_rate_radps < 0.0) {
    if (error != nullptr) {
      *error = "constraint_stabilization_rate_radps: must be a finite number >= 0 (got " +
               std::to_string(constraint_stabilization_rate_radps) + ")";
    }
    return false;
  }
  return true;
}

UnifiedDynamics::UnifiedDynamics(const VehicleParams& vehicle, const DynamicsParams& options)
    : vehicle_(vehicle), options_(options) {
  std::string error;
  if (!vehicle.IsValid(&error)) throw std::invalid_argument("UnifiedDynamics: invalid VehicleParams: " + error);
  if (!options.IsValid(&error)) throw std::invalid_argument("UnifiedDynamics: invalid DynamicsParams: " + error);
  c_.m = vehicle_.mass_kg;
  c_.g = vehicle_.gravity_mps2;
  c_.h_c = vehicle_.contact_height_m();
  c_.k = options_.constraint_stabilization_rate_radps;
  c_.J = vehicle_.inertia_diag_kgm2;
  c_.J_inv = c_.J.cwiseInverse();
}

State UnifiedDynamics::make_state(const Eigen::Vector3d& p_W, const Eigen::Vector4d& q_WB, const Eigen::Vector3d& v_W,
                                  const Eigen::Vector3d& w_B) {
  State x;
  x << p_W, q_WB, v_W, w_B;
  return x;
}

State UnifiedDynamics::derivative(const State& x, const Input& u, Mode mode) const {
  const Constants& c = c_;
  State f;
  Evaluate(c, x, u, mode, &f, nullptr, nullptr);
  return f;
}

State UnifiedDynamics::derivative(const State& x, const Input& u, Mode mode, StateJacobian* dfdx,
                                  InputJacobian* dfdu) const {
  const Constants& c = c_;
  State f;
  if (dfdx == nullptr && dfdu == nullptr) {
    Evaluate(c, x, u, mode, &f, nullptr, nullptr);
    return f;
  }
  FullJacobian jac;
  Evaluate(c, x, u, mode, &f, &jac, nullptr);
  if (dfdx != nullptr) *dfdx = jac.leftCols<kNx>();
  if (dfdu != nullptr) *dfdu = jac.rightCols<kNu>();
  return f;
}

ContactForces UnifiedDynamics::contact_forces(const State& x, const Input& u) const {
  const Constants& c = c_;
  State f;
  ContactForces contact;
  Evaluate(c, x, u, Mode::kAerial, &f, nullptr, &contact);
  return contact;
}

double UnifiedDynamics::normal_force_N(const State& x, const Input& u) const {
  return contact_forces(x, u).normal_force_N;
}

State UnifiedDynamics::rk4_step(const State& x, const Input& u, double dt_s, Mode mode, StateJacobian* A,
                                InputJacobian* B) const {
  const Constants& c = c_;
  const double h = dt_s;
  State k1, k2, k3, k4;
  State next;
  if (A == nullptr && B == nullptr) {
    Evaluate(c, x, u, mode, &k1, nullptr, nullptr);
    Evaluate(c, x + 0.5 * h * k1, u, mode, &k2, nullptr, nullptr);
    Evaluate(c, x + 0.5 * h * k2, u, mode, &k3, nullptr, nullptr);
    Evaluate(c, x + h * k3, u, mode, &k4, nullptr, nullptr);
    next = x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    next.segment<4>(kQuat).normalize();
    return next;
  }

  FullJacobian jac, S, dk, sum;
  dk.setZero();  // the columns ChainStage skips stay zero
  const auto chain = mode == Mode::kTerrestrial ? &ChainStage<true> : &ChainStage<false>;
  // Stage 1: the sensitivity of x itself is [I 0], so dk1 = jac1.
  Evaluate(c, x, u, mode, &k1, &jac, nullptr);
  sum = jac;
  S.setZero();
  S.leftCols<kNx>().setIdentity();
  S += (0.5 * h) * jac;
  // Stage 2.
  Evaluate(c, x + 0.5 * h * k1, u, mode, &k2, &jac, nullptr);
  chain(jac, S, &dk);
  sum += 2.0 * dk;
  S.setZero();
  S.leftCols<kNx>().setIdentity();
  S += (0.5 * h) * dk;
  // Stage 3.
  Evaluate(c, x + 0.5 * h * k2, u, mode, &k3, &jac, nullptr);
  chain(jac, S, &dk);
  sum += 2.0 * dk;
  S.setZero();
  S.leftCols<kNx>().setIdentity();
  S += h * dk;
  // Stage 4.
  Evaluate(c, x + h * k3, u, mode, &k4, &jac, nullptr);
  chain(jac, S, &dk);
  sum += dk;

  next = x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  FullJacobian total = (h / 6.0) * sum;
  total.leftCols<kNx>().diagonal().array() += 1.0;

  // Quaternion normalisation q / |q| and its Jacobian (I - q^ q^T) / |q|.
  const double norm = next.segment<4>(kQuat).norm();
  const Vec4 qhat = next.segment<4>(kQuat) / norm;
  next.segment<4>(kQuat) = qhat;
  const Eigen::Matrix4d P = (Eigen::Matrix4d::Identity() - qhat * qhat.transpose()) / norm;
  const Eigen::Matrix<double, 4, kNz> rows = P.lazyProduct(total.middleRows<4>(kQuat));
  total.middleRows<4>(kQuat) = rows;

  if (A != nullptr) *A = total.leftCols<kNx>();
  if (B != nullptr) *B = total.rightCols<kNu>();
  return next;
}

}  // namespace tabv::model
