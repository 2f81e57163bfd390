// Acceptance check of a trajectory: limits, clearance, ground height, flatness (see verify.hpp).
#include "tabv/planner/verify.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "tabv/planner/minco_refiner.hpp"

namespace tabv::planner {
namespace {

// Terrestrial samples whose heading rate or acceleration is above this fraction of its bound are
// refined: kRefineSteps - 1 extra samples on each side, at 1 / kRefineSteps of the period.
constexpr double kRefineFraction = 0.9;
constexpr int kRefineSteps = 5;

}  // namespace

VerifyReport verify(const model::Trajectory& trajectory, const DistanceField& field, const PlannerLimits& limits,
                    double ground_body_height_m, const VerifyParams& params) {
  VerifyReport r;
  r.min_clearance_m = std::numeric_limits<double>::infinity();
  r.min_thrust_N = std::numeric_limits<double>::infinity();
  r.min_normal_force_N = std::numeric_limits<double>::infinity();
  const model::VehicleParams& vehicle = trajectory.flatness().vehicle();
  const double thrust_min = 4.0 * vehicle.rotor_thrust_min_N;
  const double thrust_max = 4.0 * vehicle.rotor_thrust_max_N;
  const double tol = params.limit_tolerance;
  std::ostringstream why;
  auto fail = [&](double t, const char* what, double value, double bound) {
    if (!r.reason.empty()) return;
    why << what << " " << value << " beyond " << bound << " at t = " << t << " s";
    r.reason = why.str();
  };

  const double duration = trajectory.duration_s();
  const int n = std::max(2, static_cast<int>(std::ceil(duration / params.sample_period_s)) + 1);
  Eigen::Vector3d d[5];
  // Top of the flight band, set at the first sample: a start above it (SearchParams::start_band_tolerance_m)
  // raises it to the start.
  double band_top = 0.0;
  Eigen::Vector3d previous = Eigen::Vector3d::Zero();
  model::TrajectorySample sample;
  bool escaping = false;
  double escape_floor = 0.0;
  for (int k = 0; k < n; ++k) {
    const double t = duration * k / (n - 1);
    trajectory.flat_derivatives(t, d);
    const bool terrestrial = trajectory.mode_at(t) == model::Mode::kTerrestrial;
    if (k == 0) {
      band_top =
          std::max(limits.ground_height_m + limits.max_flight_height_m, d[0].z()) + params.flight_band_tolerance_m;
    }
    Eigen::Vector3d v = d[1], a = d[2];
    if (terrestrial) {
      v.z() = 0.0;
      a.z() = 0.0;
    }
    if (k > 0) {
      r.length_m += (d[0] - previous).norm();
      if (!terrestrial) r.flight_time_s += duration / (n - 1);
    }
    previous = d[0];
    ++r.samples;
    r.max_speed_mps = std::max(r.max_speed_mps, v.norm());
    if (v.norm() > tol * limits.max_speed_mps) fail(t, "speed", v.norm(), tol * limits.max_speed_mps);
    r.max_accel_mps2 = std::max(r.max_accel_mps2, a.norm());
    if (a.norm() > tol * limits.max_accel_mps2) fail(t, "acceleration", a.norm(), tol * limits.max_accel_mps2);

    // Clearance at least the radius; a trajectory that starts closer (the search's escape,
    // PlannerLimits::escape_min_clearance_m) may not come closer than its start (less kEscapeToleranceM) until
    // it is clear by the radius.
    const double clearance = field.distance(d[0]);
    r.min_clearance_m = std::min(r.min_clearance_m, clearance);
    if (k == 0 && clearance < limits.vehicle_radius_m) {
      escaping = true;
      escape_floor = std::max(limits.escape_min_clearance_m, clearance) - kEscapeToleranceM;
    }
    if (escaping && clearance >= limits.vehicle_radius_m) escaping = false;
    const double least = escaping ? escape_floor : limits.vehicle_radius_m;
    if (clearance < least) fail(t, escaping ? "clearance (escaping)" : "clearance", clearance, least);
    if (!terrestrial && d[0].z() < ground_body_height_m - params.ground_height_tolerance_m) {
      fail(t, "aerial height below the ground", d[0].z(), ground_body_height_m - params.ground_height_tolerance_m);
    }
    if (!terrestrial && d[0].z() > band_top) fail(t, "aerial height above the flight band", d[0].z(), band_top);

    if (terrestrial) {
      const double dev = std::abs(d[0].z() - ground_body_height_m);
      r.max_ground_deviation_m = std::max(r.max_ground_deviation_m, dev);
      if (dev > params.ground_height_tolerance_m)
        fail(t, "ground height deviation", dev, params.ground_height_tolerance_m);
      double w = 0.0, wd = 0.0;
      if (heading_derivatives(d[1], d[2], d[3], params.min_heading_speed_mps, &w, &wd)) {
        // Heading rates change fast in a tight turn: near a bound the peak may lie between two
        // samples, so such a sample is refined at a fifth of the period on both sides.
        const double w_bound = tol * limits.max_heading_rate_radps, wd_bound = tol * limits.max_heading_accel_radps2;
        if (std::abs(w) > kRefineFraction * w_bound || std::abs(wd) > kRefineFraction * wd_bound) {
          const double step = duration / (n - 1) / kRefineSteps;
          Eigen::Vector3d e[5];
          for (int j = -kRefineSteps + 1; j < kRefineSteps; ++j) {
            const double tj = t + j * step;
            if (j == 0 || tj < 0.0 || tj > duration) continue;
            trajectory.flat_derivatives(tj, e);
            double wj = 0.0, wdj = 0.0;
            if (trajectory.mode_at(tj) != model::Mode::kTerrestrial ||
                !heading_derivatives(e[1], e[2], e[3], params.min_heading_speed_mps, &wj, &wdj)) {
              continue;
            }
            if (std::abs(wj) > std::abs(w)) w = wj;
            if (std::abs(wdj) > std::abs(wd)) wd = wdj;
          }
        }
        r.max_heading_rate_radps = std::max(r.max_heading_rate_radps, std::abs(w));
        r.max_heading_accel_radps2 = std::max(r.max_heading_accel_radps2, std::abs(wd));
        if (std::abs(w) > tol * limits.max_heading_rate_radps) {
          fail(t, "heading rate", std::abs(w), tol * limits.max_heading_rate_radps);
        }
        if (std::abs(wd) > tol * limits.max_heading_accel_radps2) {
          fail(t, "heading acceleration", std::abs(wd), tol * limits.max_heading_accel_radps2);
        }
      }
    }

    // Flatness map of the model along the trajectory (eqs. 8-14).
    trajectory.evaluate(t, &sample);
    const double T = sample.ref.u[model::kThrust];
    r.min_thrust_N = std::min(r.min_thrust_N, T);
    r.max_thrust_N = std::max(r.max_thrust_N, T);
    if (T > thrust_max) fail(t, "thrust", T, thrust_max);
    if (T < thrust_min) fail(t, "thrust below", T, thrust_min);
    if (terrestrial) {
      r.min_normal_force_N = std::min(r.min_normal_force_N, sample.ref.normal_force_N);
      if (sample.ref.normal_force_N < -params.normal_force_tolerance_N) {
        fail(t, "normal force below", sample.ref.normal_force_N, -params.normal_force_tolerance_N);
      }
      if (sample.ref.status.thrust_insufficient) fail(t, "pitch (T <= m |a_l|), longitudinal accel", a.norm(), 0.0);
    } else if (sample.ref.status.thrust_singular) {
      fail(t, "aerial thrust acceleration |a + g|", (d[2] + Eigen::Vector3d(0, 0, vehicle.gravity_mps2)).norm(), 0.0);
    }
  }
  if (!std::isfinite(r.min_normal_force_N)) r.min_normal_force_N = 0.0;
  r.ok = r.reason.empty();
  return r;
}

}  // namespace tabv::planner
