// The RA-L 2022-style back end of the previous planner (previous_planner.hpp): the curvature
// penalty and the planner built from it.
#include "tabv/baseline/previous_planner.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "tabv/config/config.hpp"

namespace tabv::baseline {
namespace {

using Vec3 = Eigen::Vector3d;

}  // namespace

bool PreviousPlannerParams::IsValid(std::string* error) const { return config::is_valid(*this, error); }

double horizontal_curvature(const Vec3& v, const Vec3& a) {
  const double s = v.x() * v.x() + v.y() * v.y();
  if (!(s > 0.0)) return 0.0;
  return std::abs(a.y() * v.x() - a.x() * v.y()) / (s * std::sqrt(s));  // |a^T B v| / |v|^3
}

CurvaturePenalty::CurvaturePenalty(const PreviousPlannerParams& params) : params_(params) {
  std::string error;
  if (!params_.IsValid(&error)) throw std::invalid_argument("CurvaturePenalty: PreviousPlannerParams." + error);
}

double CurvaturePenalty::evaluate(planner::Mode mode, const Vec3& /*p*/, const Vec3& v, const Vec3& a,
                                  const Vec3& /*j*/, Vec3* /*g_p*/, Vec3* g_v, Vec3* g_a, Vec3* /*g_j*/) const {
  if (mode != planner::Mode::kTerrestrial) return 0.0;
  const double v0 = params_.min_curvature_speed_mps;
  const double s = v.x() * v.x() + v.y() * v.y();  // p'^T p' (horizontal)
  const double speed = std::sqrt(s);
  if (!(speed > v0) || !(s > 0.0)) return 0.0;
  const double c = a.y() * v.x() - a.x() * v.y();  // p''^T B p'
  const double s15 = s * speed;
  const double kappa = std::abs(c) / s15;
  const double excess = kappa - params_.max_curvature_per_m;
  if (excess <= 0.0) return 0.0;
  // Smoothstep fade rho(|v_h|): 0 at v0, 1 at 2 v0 (the same shape as the planner's J_n fade).
  const double x = v0 > 0.0 ? std::min((speed - v0) / v0, 1.0) : 1.0;
  const double rho = x * x * (3.0 - 2.0 * x);
  const Vec3 vh(v.x(), v.y(), 0.0);
  const Vec3 drho_dv = x < 1.0 ? Vec3((6.0 * x * (1.0 - x) / v0) * vh / speed) : Vec3::Zero();
  // dkappa/dv = sgn(c) B^T a / |v|^3 - 3 |c| v_h / |v|^5, dkappa/da = sgn(c) B v / |v|^3.
  const double sgn = c >= 0.0 ? 1.0 : -1.0;
  const Vec3 BTa(a.y(), -a.x(), 0.0);
  const Vec3 Bv(-v.y(), v.x(), 0.0);
  const Vec3 dk_dv = sgn * BTa / s15 - 3.0 * std::abs(c) * vh / (s15 * s);
  const Vec3 dk_da = sgn * Bv / s15;
  const double w = params_.weight_curvature;
  const double pen = excess * excess;
  *g_v += w * (rho * 2.0 * excess * dk_dv + pen * drho_dv);
  *g_a += w * rho * 2.0 * excess * dk_da;
  return w * rho * pen;
}

planner::CostVariant previous_cost(const PreviousPlannerParams& params) {
  planner::CostVariant variant;
  variant.mask.nonholonomic = false;  // no J_n (eqs. 25-29)
  variant.extra = std::make_shared<const CurvaturePenalty>(params);
  return variant;
}

planner::RefinerOptions previous_refiner_options(planner::RefinerOptions options, const PreviousPlannerParams& params) {
  if (!params.align_end_headings) options.rest_accel_mps2 = 0.0;
  return options;
}

planner::Planner make_previous_planner(const planner::PlannerLimits& limits, const planner::SearchParams& search,
                                       const planner::RefinerOptions& refiner, const planner::VerifyParams& verify,
                                       const planner::RetryParams& retry, const model::VehicleParams& vehicle,
                                       const PreviousPlannerParams& params, const model::FlatnessParams& flatness) {
  return planner::Planner(limits, search, previous_refiner_options(refiner, params), verify, retry, vehicle, flatness,
                          previous_cost(params));
}

}  // namespace tabv::baseline
