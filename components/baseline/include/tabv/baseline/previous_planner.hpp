#pragma once
/// @file
/// The previous planner (Zhang et al., RA-L 2022), the paper's planning baseline (Sec. VI-B.1,
/// Fig. 5): the same front end (tabv::planner::KinodynamicSearch) and the same facade, verification
/// and retries (tabv::planner::Planner), with a MINCO back end in the RA-L 2022 style. That back end
/// treats the vehicle as a quadrotor (flat outputs p, yaw along the velocity) with a curvature limit
/// on terrestrial pieces and nothing else of the ground dynamics:
///   * no J_n (eqs. 25-29: no heading-rate or heading-acceleration terms), switched off through
///     planner::CostVariant::mask;
///   * instead, on terrestrial pieces, the RA-L code's curvature penalty (bspline_optimizer.cpp:
///     (kappa - kappa_max)^2 where kappa > kappa_max, kappa_max = 0.5 1/m) on the MINCO samples,
///       kappa = |p''^T B p'| / |p'|^3   (horizontal parts, B the 90-degree rotation of eq. 25),
///     weighted by weight_curvature in place of lambda_n (CurvaturePenalty, a planner::SamplePenalty);
///   * no alignment of the end velocities with the headings (the paper's first step of J_n): a
///     terrestrial start or goal at rest gets zero acceleration, as the RA-L B-spline's boundary
///     states do (align_end_headings = false).
/// J_t, J_s (with the height held on terrestrial pieces), J_c and the jerk energy are the planner's.
/// So the comparison isolates the paper's contribution: the nonholonomic terms.

#include <string>

#include <Eigen/Core>

#include "tabv/model/flatness.hpp"
#include "tabv/model/vehicle_params.hpp"
#include "tabv/planner/minco_refiner.hpp"
#include "tabv/planner/planner.hpp"
#include "tabv/planner/planner_params.hpp"

namespace tabv::baseline {

/// The RA-L 2022 back end's terrestrial term (see the file comment).
struct PreviousPlannerParams {
  double max_curvature_per_m = 0.5;  ///< kappa_max of the RA-L code (minimum turn radius 2 m)
  double weight_curvature = 5.0;     ///< weight of the curvature penalty (takes lambda_n's place)
  /// kappa is singular at v = 0: the penalty is 0 below this horizontal speed and fades in (smoothstep)
  /// up to twice it, as the planner's J_n does.
  double min_curvature_speed_mps = 0.05;
  /// true: a terrestrial start or goal at rest accelerates along its heading (the paper's alignment);
  /// false (RA-L 2022): zero boundary acceleration.
  bool align_end_headings = false;

  template <class V>
  void visit(V& v) {
    v("max_curvature_per_m", max_curvature_per_m, {"1/m", 0.01, 100.0, "kappa_max: terrestrial curvature limit"});
    v("weight_curvature", weight_curvature, {"", 0.0, 1.0e6, "weight of the curvature penalty"});
    v("min_curvature_speed_mps", min_curvature_speed_mps,
      {"m/s", 0.0, 5.0, "no curvature term below this speed (fades in up to twice it)"});
    v("align_end_headings", align_end_headings,
      {"", {}, {}, "accelerate along the heading at rest ends (the paper's alignment; off in RA-L 2022)"});
  }
  bool IsValid(std::string* error) const;
};

/// kappa = |a_h^T B v_h| / |v_h|^3 of the horizontal parts (0 when v_h = 0).
double horizontal_curvature(const Eigen::Vector3d& v, const Eigen::Vector3d& a);

/// The curvature penalty per sample: on terrestrial pieces
///   weight_curvature * rho(|v_h|) * (kappa - kappa_max)^2  where kappa > kappa_max,
/// rho the smoothstep fade of min_curvature_speed_mps; 0 on aerial pieces.
class CurvaturePenalty final : public planner::SamplePenalty {
 public:
  /// Throws std::invalid_argument for invalid params.
  explicit CurvaturePenalty(const PreviousPlannerParams& params);
  double evaluate(planner::Mode mode, const Eigen::Vector3d& p, const Eigen::Vector3d& v, const Eigen::Vector3d& a,
                  const Eigen::Vector3d& j, Eigen::Vector3d* g_p, Eigen::Vector3d* g_v, Eigen::Vector3d* g_a,
                  Eigen::Vector3d* g_j) const override;

 private:
  PreviousPlannerParams params_;
};

/// The RA-L 2022 back end's cost: the planner's without J_n, plus CurvaturePenalty.
planner::CostVariant previous_cost(const PreviousPlannerParams& params);

/// The planner's refiner options as the previous planner uses them (rest_accel_mps2 = 0 unless
/// align_end_headings).
planner::RefinerOptions previous_refiner_options(planner::RefinerOptions options, const PreviousPlannerParams& params);

/// The previous planner: planner::Planner with the RA-L 2022 back end. Same front end, verification
/// and retries as the proposed planner. Throws std::invalid_argument for invalid params.
planner::Planner make_previous_planner(const planner::PlannerLimits& limits, const planner::SearchParams& search,
                                       const planner::RefinerOptions& refiner, const planner::VerifyParams& verify,
                                       const planner::RetryParams& retry, const model::VehicleParams& vehicle,
                                       const PreviousPlannerParams& params,
                                       const model::FlatnessParams& flatness = model::FlatnessParams());

}  // namespace tabv::baseline
