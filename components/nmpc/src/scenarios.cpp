#include "tabv/nmpc/scenarios.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>

namespace tabv {
namespace nmpc {
namespace {

// S(r) = integral of the quintic smoothstep s(r) = 10 r^3 - 15 r^4 + 6 r^5, and s, s'.
double SmoothIntegral(double r) { return r * r * r * r * (2.5 - 3.0 * r + r * r); }
double Smooth(double r) { return r * r * r * (10.0 - 15.0 * r + 6.0 * r * r); }
double SmoothDot(double r) { return 30.0 * r * r * (1.0 - r) * (1.0 - r); }

}  // namespace

std::vector<model::TrajectoryPiece> FitPieces(const std::function<CurvePoint(double)>& curve, double duration_s,
                                              double piece_s, const std::function<model::Mode(double)>& mode) {
  if (!(duration_s > 0.0) || !(piece_s > 0.0)) throw std::invalid_argument("FitPieces: durations must be > 0");
  std::vector<model::TrajectoryPiece> pieces;
  const int n = std::max(1, static_cast<int>(std::ceil(duration_s / piece_s - 1e-9)));
  for (int i = 0; i < n; ++i) {
    const double t0 = i * piece_s;
    const double t1 = std::min(duration_s, (i + 1) * piece_s);
    const double h = t1 - t0;
    const CurvePoint a = curve(t0);
    const CurvePoint b = curve(t1);
    model::TrajectoryPiece piece;
    piece.duration_s = h;
    piece.mode = mode(0.5 * (t0 + t1));
    piece.direction = 1;
    piece.coeffs[0] = a.p;
    piece.coeffs[1] = a.v;
    piece.coeffs[2] = 0.5 * a.a;
    Eigen::Matrix3d K;
    K << h * h * h, h * h * h * h, h * h * h * h * h, 3 * h * h, 4 * h * h * h, 5 * h * h * h * h, 6 * h, 12 * h * h,
        20 * h * h * h;
    const Eigen::PartialPivLU<Eigen::Matrix3d> lu(K);
    for (int axis = 0; axis < 3; ++axis) {
      const double c0 = a.p(axis), c1 = a.v(axis), c2 = 0.5 * a.a(axis);
      const Eigen::Vector3d rhs(b.p(axis) - (c0 + c1 * h + c2 * h * h), b.v(axis) - (c1 + 2 * c2 * h),
                                b.a(axis) - 2 * c2);
      const Eigen::Vector3d c = lu.solve(rhs);
      piece.coeffs[3](axis) = c(0);
      piece.coeffs[4](axis) = c(1);
      piece.coeffs[5](axis) = c(2);
    }
    pieces.push_back(piece);
  }
  return pieces;
}

namespace {
struct LemniscateShape {
  double amplitude_m;
  double omega_radps;
};

LemniscateShape Shape(const LemniscateOptions& o) {
  // Speed^2 = (a w)^2 (cos^2 th + cos^2 2th): max 2 (a w)^2 at the crossing.
  // |acc| = a w^2 sqrt(sin^2 th + 4 sin^2 2th) at constant rate.
  double k2 = 0.0;
  for (int i = 0; i <= 2000; ++i) {
    const double th = M_PI * i / 2000.0;
    k2 = std::max(k2, std::sin(th) * std::sin(th) + 4.0 * std::sin(2 * th) * std::sin(2 * th));
  }
  const double aw = o.max_speed_mps / std::sqrt(2.0);
  const double omega = o.max_accel_mps2 / (aw * std::sqrt(k2));
  return {aw / omega, omega};
}
}  // namespace

CurvePoint LemniscatePoint(const LemniscateOptions& o, double z_m, double t_s) {
  const LemniscateShape shape = Shape(o);
  const double a = shape.amplitude_m;
  const double w = shape.omega_radps;
  double th = 0.0, th_d = 0.0, th_dd = 0.0;
  if (t_s < o.ramp_s) {
    const double r = std::max(0.0, t_s) / o.ramp_s;
    th = w * o.ramp_s * SmoothIntegral(r);
    th_d = w * Smooth(r);
    th_dd = w / o.ramp_s * SmoothDot(r);
  } else {
    th = w * (0.5 * o.ramp_s + (t_s - o.ramp_s));
    th_d = w;
  }
  CurvePoint c;
  c.p = Eigen::Vector3d(a * std::sin(th), 0.5 * a * std::sin(2 * th), z_m);
  c.v = Eigen::Vector3d(a * std::cos(th) * th_d, a * std::cos(2 * th) * th_d, 0.0);
  c.a = Eigen::Vector3d(-a * std::sin(th) * th_d * th_d + a * std::cos(th) * th_dd,
                        -2 * a * std::sin(2 * th) * th_d * th_d + a * std::cos(2 * th) * th_dd, 0.0);
  return c;
}

std::shared_ptr<const model::Trajectory> MakeLemniscate(const LemniscateOptions& options, model::Mode mode,
                                                        const model::VehicleParams& vehicle) {
  const double z = mode == model::Mode::kTerrestrial ? vehicle.contact_height_m() : options.height_m;
  auto pieces = FitPieces([&](double t) { return LemniscatePoint(options, z, t); }, options.duration_s, options.piece_s,
                          [mode](double) { return mode; });
  return std::make_shared<const model::Trajectory>(std::move(pieces), model::YawPolicy::kAlongVelocity, 0.0, vehicle);
}

std::shared_ptr<const model::Trajectory> MakeTakeoffLanding(const HopOptions& o, const model::VehicleParams& vehicle) {
  const double h_c = vehicle.contact_height_m();
  const double c = o.cruise_mps;
  const double ta = 2.0;                           // acceleration / braking time
  const double t_brake = o.duration_s - ta - 1.0;  // stop 1 s before the end
  auto curve = [=](double t) {
    CurvePoint p;
    const double x_brake = c * (0.5 * ta + (t_brake - ta));
    if (t < ta) {
      const double r = std::max(0.0, t) / ta;
      p.p.x() = c * ta * SmoothIntegral(r);
      p.v.x() = c * Smooth(r);
      p.a.x() = c / ta * SmoothDot(r);
    } else if (t < t_brake) {
      p.p.x() = c * (0.5 * ta + (t - ta));
      p.v.x() = c;
    } else if (t < t_brake + ta) {
      const double r = (t - t_brake) / ta;
      p.p.x() = x_brake + c * (t - t_brake) - c * ta * SmoothIntegral(r);
      p.v.x() = c * (1.0 - Smooth(r));
      p.a.x() = -c / ta * SmoothDot(r);
    } else {
      p.p.x() = x_brake + 0.5 * c * ta;
    }
    p.p.z() = h_c;
    if (t > o.takeoff_s && t < o.landing_s) {
      // z = h_c + 64 H r^3 (1 - r)^3: zero height, speed and acceleration at both mode changes.
      const double d = o.landing_s - o.takeoff_s;
      const double r = (t - o.takeoff_s) / d;
      const double f = r * r * r * (1 - r) * (1 - r) * (1 - r);
      const double f1 = 3 * r * r * (1 - r) * (1 - r) * (1 - 2 * r);
      const double f2 = 6 * r * (1 - r) * (1 - 2 * r) * (1 - 2 * r) - 6 * r * r * (1 - r) * (1 - r);
      p.p.z() = h_c + 64.0 * o.hop_height_m * f;
      p.v.z() = 64.0 * o.hop_height_m * f1 / d;
      p.a.z() = 64.0 * o.hop_height_m * f2 / (d * d);
    }
    return p;
  };
  auto mode = [=](double t) {
    return t > o.takeoff_s && t < o.landing_s ? model::Mode::kAerial : model::Mode::kTerrestrial;
  };
  auto pieces = FitPieces(curve, o.duration_s, o.piece_s, mode);
  return std::make_shared<const model::Trajectory>(std::move(pieces), model::YawPolicy::kAlongVelocity, 0.0, vehicle);
}

std::shared_ptr<const model::Trajectory> MakeHover(const Eigen::Vector3d& p_W, double yaw_rad, double duration_s,
                                                   const model::VehicleParams& vehicle) {
  model::TrajectoryPiece piece;
  piece.duration_s = duration_s;
  piece.coeffs[0] = p_W;
  piece.mode = model::Mode::kAerial;
  return std::make_shared<const model::Trajectory>(std::vector<model::TrajectoryPiece>{piece},
                                                   model::YawPolicy::kConstant, yaw_rad, vehicle);
}

}  // namespace nmpc
}  // namespace tabv
