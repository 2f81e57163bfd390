// Benchmark lemniscates (see lemniscate.hpp for the curve, the phase schedule and the scaling).
#include "tabv/baseline/bench/lemniscate.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "tabv/nmpc/scenarios.hpp"

namespace tabv::baseline::bench {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Quintic smoothstep s(r) = 10 r^3 - 15 r^4 + 6 r^5, its integral S(r) (S(1) = 1/2) and s'(r).
double Smooth(double r) { return r * r * r * (10.0 - 15.0 * r + 6.0 * r * r); }
double SmoothIntegral(double r) { return r * r * r * r * (2.5 - 3.0 * r + r * r); }
double SmoothDot(double r) { return 30.0 * r * r * (1.0 - r) * (1.0 - r); }

}  // namespace

LemniscateSpec Lemniscate2dSpec() {
  LemniscateSpec s;
  s.max_speed_mps = 2.0;
  s.max_accel_mps2 = 1.8;
  s.crossing_straightening = 0.0;
  s.lobes = 4;
  s.aerial_odd_lobes = false;
  return s;
}

LemniscateSpec Lemniscate3dSpec() {
  LemniscateSpec s;
  s.max_speed_mps = 3.0;
  s.max_accel_mps2 = 2.5;
  s.crossing_straightening = 1.0;
  s.lobes = 5;
  s.aerial_odd_lobes = true;
  s.height_m = 1.0;
  return s;
}

Lemniscate::Lemniscate(const LemniscateSpec& spec, const model::VehicleParams& vehicle)
    : spec_(spec), vehicle_(vehicle) {
  if (!(spec.max_speed_mps > 0.0) || !std::isfinite(spec.max_speed_mps)) {
    throw std::invalid_argument("LemniscateSpec.max_speed_mps: must be a finite number > 0");
  }
  if (!(spec.max_accel_mps2 > 0.0) || !std::isfinite(spec.max_accel_mps2)) {
    throw std::invalid_argument("LemniscateSpec.max_accel_mps2: must be a finite number > 0");
  }
  if (spec.lobes < 2) throw std::invalid_argument("LemniscateSpec.lobes: must be >= 2 (ramp up and ramp down)");
  if (!(spec.crossing_straightening >= 0.0 && spec.crossing_straightening <= 1.0)) {
    throw std::invalid_argument("LemniscateSpec.crossing_straightening: must be in [0, 1]");
  }
  if (!(spec.height_m >= 0.0) || !std::isfinite(spec.height_m)) {
    throw std::invalid_argument("LemniscateSpec.height_m: must be a finite number >= 0");
  }
  if (!(spec.piece_s > 0.0) || !std::isfinite(spec.piece_s)) {
    throw std::invalid_argument("LemniscateSpec.piece_s: must be a finite number > 0");
  }
  // Time scaling: with the phase rate w, |v| grows like w and |a| like w^2 for any amplitude. For an
  // amplitude A the limits give w_v = v_max / V1(A) and w_a = sqrt(a_max / A1(A)) (V1, A1 at w = 1);
  // both limits are reached where w_v = w_a. w_v - w_a falls monotonically with A (V1 and A1 grow
  // like A, plus the fixed climb), so bisect on log A.
  double lo = 0.05, hi = 200.0;
  for (int it = 0; it < 60; ++it) {
    const double mid = std::sqrt(lo * hi);
    SetScale(mid, 1.0);
    double v1 = 0.0, a1 = 0.0;
    Sample(&v1, &a1);
    const double w_v = spec.max_speed_mps / v1;
    const double w_a = std::sqrt(spec.max_accel_mps2 / a1);
    (w_v > w_a ? lo : hi) = mid;
  }
  const double amplitude = std::sqrt(lo * hi);
  SetScale(amplitude, 1.0);
  double v1 = 0.0, a1 = 0.0;
  Sample(&v1, &a1);
  SetScale(amplitude, std::min(spec.max_speed_mps / v1, std::sqrt(spec.max_accel_mps2 / a1)));
  // The limits as reached on the real time grid (1 ms).
  max_speed_ = 0.0;
  max_accel_ = 0.0;
  const int n = static_cast<int>(std::floor(duration_s() / 1e-3));
  for (int i = 0; i <= n; ++i) {
    const LemniscatePoint q = Evaluate(1e-3 * i);
    max_speed_ = std::max(max_speed_, q.v.norm());
    max_accel_ = std::max(max_accel_, q.a.norm());
  }
}

void Lemniscate::SetScale(double amplitude_m, double omega) {
  amplitude_m_ = amplitude_m;
  omega_ = omega;
  const double ramp_s = 2.0 * kPi / omega;
  const double lobe_s = kPi / omega;
  lobe_start_s_.assign(static_cast<size_t>(spec_.lobes) + 1, 0.0);
  for (int j = 0; j < spec_.lobes; ++j) {
    const bool ramp = j == 0 || j == spec_.lobes - 1;
    lobe_start_s_[static_cast<size_t>(j) + 1] = lobe_start_s_[static_cast<size_t>(j)] + (ramp ? ramp_s : lobe_s);
  }
}

void Lemniscate::Sample(double* max_speed, double* max_accel) const {
  *max_speed = 0.0;
  *max_accel = 0.0;
  for (int j = 0; j < spec_.lobes; ++j) {
    const double t0 = lobe_start_s(j), t1 = lobe_start_s(j + 1);
    for (int i = 0; i <= 2000; ++i) {
      const LemniscatePoint q = Evaluate(t0 + (t1 - t0) * i / 2000.0);
      *max_speed = std::max(*max_speed, q.v.norm());
      *max_accel = std::max(*max_accel, q.a.norm());
    }
  }
}

double Lemniscate::initial_heading_rad() const {
  const LemniscatePoint q = Curve(0, 0.0, 1.0, 0.0);
  return std::atan2(q.v.y(), q.v.x());
}

void Lemniscate::Phase(double t_s, int* lobe, double* theta, double* theta_dot, double* theta_ddot) const {
  const double t = std::clamp(t_s, 0.0, duration_s());
  int j = 0;
  while (j + 1 < spec_.lobes && t >= lobe_start_s(j + 1)) ++j;
  const double tau = t - lobe_start_s(j);
  const double w = omega_;
  const double ramp_s = 2.0 * kPi / w;
  *lobe = j;
  if (j == 0) {
    const double r = std::clamp(tau / ramp_s, 0.0, 1.0);
    *theta = w * ramp_s * SmoothIntegral(r);
    *theta_dot = w * Smooth(r);
    *theta_ddot = w / ramp_s * SmoothDot(r);
  } else if (j == spec_.lobes - 1) {
    const double r = std::clamp(tau / ramp_s, 0.0, 1.0);
    *theta = j * kPi + w * ramp_s * (r - SmoothIntegral(r));
    *theta_dot = w * (1.0 - Smooth(r));
    *theta_ddot = -w / ramp_s * SmoothDot(r);
  } else {
    *theta = j * kPi + w * tau;
    *theta_dot = w;
    *theta_ddot = 0.0;
  }
}

LemniscatePoint Lemniscate::Curve(int lobe, double theta, double theta_dot, double theta_ddot) const {
  const double A = amplitude_m_;
  const double k = spec_.crossing_straightening;
  const double s = std::sin(theta), c = std::cos(theta);
  LemniscatePoint q;
  q.p = Eigen::Vector3d(A * s, A * (s * c + 0.5 * k * s * s * s * c), vehicle_.contact_height_m());
  // First and second derivatives of the path with respect to theta.
  Eigen::Vector3d d1(A * c, A * (std::cos(2.0 * theta) + 0.5 * k * (3.0 * s * s * c * c - s * s * s * s)), 0.0);
  Eigen::Vector3d d2(-A * s,
                     A * (-2.0 * std::sin(2.0 * theta) + 0.5 * k * (6.0 * s * c * c * c - 10.0 * s * s * s * c)), 0.0);
  q.aerial = lobe_is_aerial(lobe);
  if (q.aerial) {
    // z = h_c + H 64 r^3 (1 - r)^3, r = (theta - lobe pi) / pi.
    const double H = spec_.height_m;
    const double r = std::clamp((theta - lobe * kPi) / kPi, 0.0, 1.0);
    const double u = 1.0 - r;
    q.p.z() += H * 64.0 * r * r * r * u * u * u;
    d1.z() = H * 64.0 * 3.0 * r * r * u * u * (1.0 - 2.0 * r) / kPi;
    d2.z() = H * 64.0 * (6.0 * r * u * (1.0 - 2.0 * r) * (1.0 - 2.0 * r) - 6.0 * r * r * u * u) / (kPi * kPi);
  }
  q.v = d1 * theta_dot;
  q.a = d2 * theta_dot * theta_dot + d1 * theta_ddot;
  return q;
}

LemniscatePoint Lemniscate::Evaluate(double t_s) const {
  int lobe = 0;
  double th = 0.0, th_d = 0.0, th_dd = 0.0;
  Phase(t_s, &lobe, &th, &th_d, &th_dd);
  return Curve(lobe, th, th_d, th_dd);
}

std::shared_ptr<const model::Trajectory> Lemniscate::MakeTrajectory() const {
  std::vector<model::TrajectoryPiece> pieces;
  for (int j = 0; j < spec_.lobes; ++j) {
    const double t0 = lobe_start_s(j);
    const double T = lobe_start_s(j + 1) - t0;
    const int n = std::max(1, static_cast<int>(std::lround(T / spec_.piece_s)));
    const model::Mode mode = lobe_is_aerial(j) ? model::Mode::kAerial : model::Mode::kTerrestrial;
    // Evaluate the lobe's own phase at its end too (the next lobe starts there with the same values).
    const std::vector<model::TrajectoryPiece> lobe_pieces = nmpc::FitPieces(
        [&](double tau) {
          int lobe = 0;
          double th = 0.0, th_d = 0.0, th_dd = 0.0;
          Phase(t0 + std::min(tau, T * (1.0 - 1e-12)), &lobe, &th, &th_d, &th_dd);
          const LemniscatePoint q = Curve(j, th, th_d, th_dd);
          nmpc::CurvePoint c;
          c.p = q.p;
          c.v = q.v;
          c.a = q.a;
          return c;
        },
        T, T / n, [mode](double) { return mode; });
    pieces.insert(pieces.end(), lobe_pieces.begin(), lobe_pieces.end());
  }
  return std::make_shared<const model::Trajectory>(std::move(pieces), model::YawPolicy::kAlongVelocity, 0.0, vehicle_);
}

}  // namespace tabv::baseline::bench
