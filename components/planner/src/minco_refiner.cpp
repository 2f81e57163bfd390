// MINCO back end: costs of eqs. 21-29, their gradients through the adjoint of minco.hpp, and the
// Ceres L-BFGS solve over (q, tau).
#include "tabv/planner/minco_refiner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <ceres/gradient_problem.h>
#include <ceres/gradient_problem_solver.h>

namespace tabv::planner {
namespace {

using Vec3 = Eigen::Vector3d;
using Beta = Eigen::Matrix<double, 6, 1>;

// beta^(k)(t) for k = 0..4 at once (rows of the 6 x 5 result are powers, columns derivative orders).
void BasisUpTo4(double t, Beta out[5]) {
  const double t2 = t * t, t3 = t2 * t, t4 = t3 * t, t5 = t4 * t;
  out[0] << 1.0, t, t2, t3, t4, t5;
  out[1] << 0.0, 1.0, 2.0 * t, 3.0 * t2, 4.0 * t3, 5.0 * t4;
  out[2] << 0.0, 0.0, 2.0, 6.0 * t, 12.0 * t2, 20.0 * t3;
  out[3] << 0.0, 0.0, 0.0, 6.0, 24.0 * t, 60.0 * t2;
  out[4] << 0.0, 0.0, 0.0, 0.0, 24.0, 120.0 * t;
}

Vec3 Horizontal(const Vec3& x) { return Vec3(x.x(), x.y(), 0.0); }

}  // namespace

const char* ToString(RefinerStatus status) {
  switch (status) {
    case RefinerStatus::kConverged:
      return "converged";
    case RefinerStatus::kNoConvergence:
      return "no_convergence";
    case RefinerStatus::kFailure:
      return "failure";
    case RefinerStatus::kInvalidInput:
      return "invalid_input";
  }
  return "unknown";
}

std::string RefinerSummary::BriefReport() const {
  std::ostringstream s;
  s << "MINCO refinement: " << ToString(status) << ", " << iterations << " iterations, " << cost_evaluations
    << " evaluations, cost " << initial.total << " -> " << final.total << " (J_t " << final.time << ", J_s "
    << final.state << ", J_c " << final.collision << ", J_n " << final.nonholonomic << ", J_e " << final.energy << "), "
    << time_s * 1e3 << " ms";
  if (!message.empty()) s << ": " << message;
  return s.str();
}

bool heading_derivatives(const Vec3& v, const Vec3& a, const Vec3& j, double min_speed, double* phi_dot,
                         double* phi_ddot, Vec3* dphi_dot_dv, Vec3* dphi_dot_da, Vec3* dphi_ddot_dv, Vec3* dphi_ddot_da,
                         Vec3* dphi_ddot_dj) {
  const double s = v.x() * v.x() + v.y() * v.y();  // p'^T p' (horizontal)
  if (!(s > 0.0) || s < min_speed * min_speed) return false;
  const Vec3 Bv(-v.y(), v.x(), 0.0);   // B p'
  const Vec3 BTa(a.y(), -a.x(), 0.0);  // B^T p''
  const Vec3 BTj(j.y(), -j.x(), 0.0);  // B^T p'''
  const Vec3 vh = Horizontal(v), ah = Horizontal(a);
  const double c1 = ah.dot(Bv);             // p''^T B p'
  const double c2 = Horizontal(j).dot(Bv);  // p'''^T B p'
  const double d = ah.dot(vh);              // p''^T p'
  const double s2 = s * s;
  *phi_dot = c1 / s;                       // eq. 25
  *phi_ddot = c2 / s - 2.0 * c1 * d / s2;  // eq. 26
  if (dphi_dot_dv != nullptr) *dphi_dot_dv = BTa / s - 2.0 * c1 * vh / s2;
  if (dphi_dot_da != nullptr) *dphi_dot_da = Bv / s;
  if (dphi_ddot_dv != nullptr) {
    *dphi_ddot_dv = BTj / s - 2.0 * c2 * vh / s2 - 2.0 * (d * BTa + c1 * ah) / s2 + 8.0 * c1 * d * vh / (s2 * s);
  }
  if (dphi_ddot_da != nullptr) *dphi_ddot_da = -2.0 * (d * Bv + c1 * vh) / s2;
  if (dphi_ddot_dj != nullptr) *dphi_ddot_dj = Bv / s;
  return true;
}

// ---- TrajectoryCost -------------------------------------------------------------------------------

TrajectoryCost::TrajectoryCost(const RefinerOptions& options, const PlannerLimits& limits, double ground_body_height_m,
                               const DistanceField* field, const RefinerProblem& problem, CostMask mask,
                               const SamplePenalty* extra)
    : options_(options),
      limits_(limits),
      ground_z_(ground_body_height_m),
      z_top_(limits.ground_height_m + limits.max_flight_height_m),
      field_(field),
      modes_(problem.modes),
      mask_(mask),
      extra_(extra),
      m_(static_cast<int>(problem.durations.size())) {
  minco_.set_conditions(problem.head, problem.tail, m_);
  grad_c_.resize(6 * m_, 3);
  partial_T_.resize(m_);
  const std::size_t samples = static_cast<std::size_t>(m_) * static_cast<std::size_t>(options_.samples_per_piece);
  clear_anchor_.assign(samples, Vec3::Zero());
  clear_margin_.assign(samples, -1.0);  // < 0: query
  if (field_ != nullptr && !field_->bounds().isEmpty()) {
    has_box_ = true;
    box_lo_ = field_->bounds().min();
    box_hi_ = field_->bounds().max();
  }
}

double TrajectoryCost::evaluate(const Eigen::Matrix3Xd& q, const Eigen::VectorXd& T, Eigen::Matrix3Xd* grad_q,
                                Eigen::VectorXd* grad_T, CostTerms* terms) {
  const bool want_grad = grad_q != nullptr && grad_T != nullptr;
  minco_.set_parameters(q, T);
  const Eigen::MatrixXd& c = minco_.coefficients();
  grad_c_.setZero();
  partial_T_.setZero();
  CostTerms j;

  if (mask_.energy) {  // J_e: energy() adds unit-weight partials into the (still zero) workspace
    j.energy = minco_.energy(want_grad ? &grad_c_ : nullptr, want_grad ? &partial_T_ : nullptr);
    grad_c_ *= options_.weight_energy;
    partial_T_ *= options_.weight_energy;
  }
  if (mask_.time) {  // eq. 21
    j.time = T.sum();
    partial_T_.array() += options_.weight_time;
  }

  const int kappa = options_.samples_per_piece;
  const double margin2 = options_.limit_margin * options_.limit_margin;
  const double v2max = margin2 * limits_.max_speed_mps * limits_.max_speed_mps;
  const double a2max = margin2 * limits_.max_accel_mps2 * limits_.max_accel_mps2;
  const double w2max = margin2 * limits_.max_heading_rate_radps * limits_.max_heading_rate_radps;
  const double al2max = margin2 * limits_.max_heading_accel_radps2 * limits_.max_heading_accel_radps2;
  const double ds = limits_.safety_distance_m;
  Beta beta[5];
  for (int i = 0; i < m_; ++i) {
    const bool terrestrial = modes_[static_cast<std::size_t>(i)] == Mode::kTerrestrial;
    const Eigen::Matrix<double, 6, 3> ci = c.block<6, 3>(6 * i, 0);
    for (int k = 0; k < kappa; ++k) {
      const double alpha = static_cast<double>(k) / kappa;
      const double t = alpha * T[i];
      BasisUpTo4(t, beta);
      const Vec3 p = ci.transpose() * beta[0];
      const Vec3 v = ci.transpose() * beta[1];
      const Vec3 a = ci.transpose() * beta[2];
      const Vec3 jr = ci.transpose() * beta[3];
      const Vec3 sn = ci.transpose() * beta[4];
      Vec3 gp = Vec3::Zero(), gv = Vec3::Zero(), ga = Vec3::Zero(), gj = Vec3::Zero();

      if (mask_.state) {  // eqs. 22-23; horizontal v, a on terrestrial pieces (height fixed)
        const Vec3 ve = terrestrial ? Horizontal(v) : v;
        const Vec3 ae = terrestrial ? Horizontal(a) : a;
        const double vv = ve.squaredNorm() - v2max;
        if (vv > 0.0) {
          j.state += vv;
          gv += options_.weight_state * 2.0 * ve;
        }
        const double aa = ae.squaredNorm() - a2max;
        if (aa > 0.0) {
          j.state += aa;
          ga += options_.weight_state * 2.0 * ae;
        }
        if (terrestrial) {
          const double dz = p.z() - ground_z_;
          j.state += options_.ground_height_weight_per_m2 * dz * dz;
          gp.z() += options_.weight_state * options_.ground_height_weight_per_m2 * 2.0 * dz;
          j.state += options_.ground_vertical_accel_weight_s4pm2 * a.z() * a.z();
          ga.z() += options_.weight_state * options_.ground_vertical_accel_weight_s4pm2 * 2.0 * a.z();
        }
        // Outside the map's horizontal bounds the field has no data (it holds its border value): the
        // same weight as the flight band. Longer pieces bulge out there where a path follows the border.
        if (has_box_) {
          for (int axis = 0; axis < 2; ++axis) {
            const double out = p[axis] < box_lo_[axis]   ? p[axis] - box_lo_[axis]
                               : p[axis] > box_hi_[axis] ? p[axis] - box_hi_[axis]
                                                         : 0.0;
            if (out != 0.0) {
              j.state += options_.flight_band_weight_per_m2 * out * out;
              gp[axis] += options_.weight_state * options_.flight_band_weight_per_m2 * 2.0 * out;
            }
          }
        }
        if (!terrestrial) {
          // The flight band [ground body height, band top] (the search's height limits, Sec. IV-A).
          const double above = p.z() - z_top_;
          const double below = ground_z_ - p.z();
          const double dz = above > 0.0 ? above : (below > 0.0 ? -below : 0.0);
          if (dz != 0.0) {
            j.state += options_.flight_band_weight_per_m2 * dz * dz;
            gp.z() += options_.weight_state * options_.flight_band_weight_per_m2 * 2.0 * dz;
          }
        }
      }
      if (mask_.collision && field_ != nullptr) {  // eq. 24
        // The field changes by at most the L1 distance (DistanceField's contract): a sample within
        // d(anchor) - d_s of the point last queried for it is clear (no term, no gradient) without a query.
        const std::size_t s = static_cast<std::size_t>(i * kappa + k);
        if ((p - clear_anchor_[s]).lpNorm<1>() > clear_margin_[s]) {
          Vec3 grad_d;
          const double dist = field_->distance_and_gradient(p, &grad_d);
          clear_anchor_[s] = p;
          clear_margin_[s] = dist - ds;
          if (dist < ds) {
            j.collision += ds - dist;
            gp -= options_.weight_collision * grad_d;
          }
        }
      }
      if (mask_.nonholonomic && terrestrial) {  // eqs. 25-29
        // eqs. 25-26 are singular at v = 0: the terms fade in with a smooth ramp rho(|v_xy|) from 0 at
        // min_heading_speed to 1 at twice that, so that no sample switches its penalty on in a jump
        // (a jump stalls the line search).
        const double v0 = options_.min_heading_speed_mps;
        const double speed = std::hypot(v.x(), v.y());
        double w = 0.0, wd = 0.0;
        Vec3 dw_dv, dw_da, dwd_dv, dwd_da, dwd_dj;
        if (speed > v0 && heading_derivatives(v, a, jr, v0, &w, &wd, &dw_dv, &dw_da, &dwd_dv, &dwd_da, &dwd_dj)) {
          const double x = v0 > 0.0 ? std::min((speed - v0) / v0, 1.0) : 1.0;
          const double rho = x * x * (3.0 - 2.0 * x);
          const Vec3 drho_dv = x < 1.0 ? Vec3((6.0 * x * (1.0 - x) / v0) * Horizontal(v) / speed) : Vec3::Zero();
          const double ew = w * w - w2max;
          const double ea = wd * wd - al2max;
          double pen = 0.0;
          Vec3 gv_n = Vec3::Zero(), ga_n = Vec3::Zero(), gj_n = Vec3::Zero();
          if (ew > 0.0) {
            pen += ew;
            gv_n += 2.0 * w * dw_dv;
            ga_n += 2.0 * w * dw_da;
          }
          if (ea > 0.0) {
            pen += ea;
            gv_n += 2.0 * wd * dwd_dv;
            ga_n += 2.0 * wd * dwd_da;
            gj_n += 2.0 * wd * dwd_dj;
          }
          j.nonholonomic += rho * pen;
          gv += options_.weight_nonholonomic * (rho * gv_n + pen * drho_dv);
          ga += options_.weight_nonholonomic * rho * ga_n;
          gj += options_.weight_nonholonomic * rho * gj_n;
        }
      }
      if (extra_ != nullptr)
        j.extra += extra_->evaluate(modes_[static_cast<std::size_t>(i)], p, v, a, jr, &gp, &gv, &ga, &gj);
      if (want_grad) {
        // d/dc_i of a sample: beta^(k) (dK/dp^(k))^T; d/dT_i through t = alpha T_i.
        grad_c_.block<6, 3>(6 * i, 0) +=
            beta[0] * gp.transpose() + beta[1] * gv.transpose() + beta[2] * ga.transpose() + beta[3] * gj.transpose();
        partial_T_[i] += alpha * (gp.dot(v) + gv.dot(a) + ga.dot(jr) + gj.dot(sn));
      }
    }
  }

  j.total = (mask_.time ? options_.weight_time * j.time : 0.0) + options_.weight_state * j.state +
            options_.weight_collision * j.collision + options_.weight_nonholonomic * j.nonholonomic +
            (mask_.energy ? options_.weight_energy * j.energy : 0.0) + j.extra;
  if (terms != nullptr) *terms = j;
  if (want_grad) minco_.propagate_gradient(&grad_c_, partial_T_, grad_q, grad_T);
  return j.total;
}

// ---- Ceres ----------------------------------------------------------------------------------------

namespace {

// The decision vector x = [the free entries of q (column-major), tau (M)]. The height of a
// waypoint between two terrestrial pieces is not free: it stays at the ground body height, so that a
// stretch on the ground has p_z = z_g exactly ("height fixed on terrestrial pieces") and its height
// terms are zero there, instead of the stiff penalty holding it (which slowed L-BFGS down).
//
// With fix_mode_switches (off by default, RefinerOptions), a takeoff or landing point (between
// pieces of two modes) is not free either: it stays where the search put it, whose primitives
// climbed from there clear of the obstacles.
class DecisionVector {
 public:
  DecisionVector(const RefinerProblem& problem, double ground_z, bool fix_mode_switches) : q_(problem.waypoints) {
    const int m = static_cast<int>(problem.durations.size());
    for (int k = 0; k + 1 < m; ++k) {
      const Mode before = problem.modes[static_cast<std::size_t>(k)];
      const Mode after = problem.modes[static_cast<std::size_t>(k + 1)];
      const bool ground = before == Mode::kTerrestrial && after == Mode::kTerrestrial;
      if (fix_mode_switches && before != after) continue;  // all three axes as the search left them
      for (int axis = 0; axis < 3; ++axis) {
        if (axis == 2 && ground) {
          q_(2, k) = ground_z;
        } else {
          free_.push_back(3 * k + axis);
        }
      }
    }
    T_.resize(m);
  }
  int size() const { return static_cast<int>(free_.size()) + static_cast<int>(T_.size()); }
  int num_free_q() const { return static_cast<int>(free_.size()); }
  std::vector<double> pack(const Eigen::VectorXd& durations) const {
    std::vector<double> x(static_cast<std::size_t>(size()));
    for (std::size_t k = 0; k < free_.size(); ++k) x[k] = q_.data()[free_[k]];
    for (int i = 0; i < T_.size(); ++i) x[free_.size() + static_cast<std::size_t>(i)] = tau_from_time(durations[i]);
    return x;
  }
  /// q and T of x (q's fixed entries as set at construction).
  void unpack(const double* x, Eigen::Matrix3Xd* q, Eigen::VectorXd* T) const {
    *q = q_;
    for (std::size_t k = 0; k < free_.size(); ++k) q->data()[free_[k]] = x[k];
    T->resize(T_.size());
    for (int i = 0; i < T_.size(); ++i) (*T)[i] = time_from_tau(x[free_.size() + static_cast<std::size_t>(i)]);
  }
  /// The gradient with respect to x from those with respect to q and T.
  void gradient(const double* x, const Eigen::Matrix3Xd& gq, const Eigen::VectorXd& gT, double* g) const {
    for (std::size_t k = 0; k < free_.size(); ++k) g[k] = gq.data()[free_[k]];
    const std::size_t nq = free_.size();
    for (int i = 0; i < gT.size(); ++i) {
      g[nq + static_cast<std::size_t>(i)] = gT[i] * time_gradient_tau(x[nq + static_cast<std::size_t>(i)]);
    }
  }

 private:
  Eigen::Matrix3Xd q_;
  std::vector<int> free_;
  Eigen::VectorXd T_;
};

class CeresObjective final : public ceres::FirstOrderFunction {
 public:
  CeresObjective(TrajectoryCost* cost, const DecisionVector* layout, int* evaluations)
      : cost_(cost), layout_(layout), evaluations_(evaluations) {}
  int NumParameters() const override { return layout_->size(); }
  bool Evaluate(const double* x, double* value, double* gradient) const override {
    layout_->unpack(x, &q_, &T_);
    ++*evaluations_;
    if (gradient == nullptr) {
      *value = cost_->evaluate(q_, T_, nullptr, nullptr);
    } else {
      *value = cost_->evaluate(q_, T_, &gq_, &gT_);
      layout_->gradient(x, gq_, gT_, gradient);
    }
    return std::isfinite(*value);
  }

 private:
  TrajectoryCost* cost_;
  const DecisionVector* layout_;
  int* evaluations_;
  mutable Eigen::Matrix3Xd q_;
  mutable Eigen::VectorXd T_;
  mutable Eigen::Matrix3Xd gq_;
  mutable Eigen::VectorXd gT_;
};

}  // namespace

std::vector<model::TrajectoryPiece> to_pieces(const MincoS3& minco, const std::vector<Mode>& modes,
                                              const std::vector<int>& directions) {
  std::vector<model::TrajectoryPiece> pieces(static_cast<std::size_t>(minco.num_pieces()));
  for (int i = 0; i < minco.num_pieces(); ++i) {
    model::TrajectoryPiece& piece = pieces[static_cast<std::size_t>(i)];
    piece.duration_s = minco.durations()[i];
    for (int k = 0; k < 6; ++k)
      piece.coeffs[static_cast<std::size_t>(k)] = minco.coefficients().row(6 * i + k).transpose();
    piece.mode = modes[static_cast<std::size_t>(i)];
    piece.direction = directions[static_cast<std::size_t>(i)];
  }
  return pieces;
}

MincoRefiner::MincoRefiner(const RefinerOptions& options, const PlannerLimits& limits,
                           const model::VehicleParams& vehicle, CostVariant variant)
    : options_(options),
      limits_(limits),
      ground_z_(limits.ground_height_m + vehicle.contact_height_m()),
      variant_(std::move(variant)) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument("MincoRefiner: RefinerOptions." + error);
  if (!limits_.IsValid(&error)) throw std::invalid_argument("MincoRefiner: PlannerLimits." + error);
}

void MincoRefiner::Refine(const RefinerProblem& problem, const DistanceField& field, RefinerResult* result,
                          RefinerSummary* summary) const {
  const auto t0 = std::chrono::steady_clock::now();
  *summary = RefinerSummary();
  const int m = static_cast<int>(problem.durations.size());
  auto invalid = [summary](const std::string& msg) {
    summary->status = RefinerStatus::kInvalidInput;
    summary->message = msg;
  };
  if (m < 1) return invalid("no pieces");
  if (problem.waypoints.cols() != m - 1) return invalid("waypoints must have one column per inner junction");
  if (static_cast<int>(problem.modes.size()) != m || static_cast<int>(problem.directions.size()) != m) {
    return invalid("one mode and one direction per piece");
  }
  if (!problem.head.allFinite() || !problem.tail.allFinite() || !problem.waypoints.allFinite() ||
      !problem.durations.allFinite() || (problem.durations.array() <= 0.0).any()) {
    return invalid("non-finite conditions or durations <= 0");
  }

  TrajectoryCost cost(options_, limits_, ground_z_, &field, problem, variant_.mask, variant_.extra.get());
  const DecisionVector layout(problem, ground_z_, options_.fix_mode_switches);
  std::vector<double> x = layout.pack(problem.durations);
  Eigen::Matrix3Xd q;
  Eigen::VectorXd T;
  layout.unpack(x.data(), &q, &T);
  cost.evaluate(q, T, nullptr, nullptr, &summary->initial);

  int evaluations = 0;
  ceres::GradientProblem gradient_problem(new CeresObjective(&cost, &layout, &evaluations));
  ceres::GradientProblemSolver::Options solver_options;
  solver_options.line_search_direction_type = ceres::LBFGS;
  solver_options.max_lbfgs_rank = options_.lbfgs_rank;
  solver_options.function_tolerance = options_.function_tolerance;
  solver_options.gradient_tolerance = options_.gradient_tolerance;
  solver_options.parameter_tolerance = 1e-14;
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;
  // The penalties are piecewise smooth (max(., 0)), and a Wolfe line search can stall on a kink with
  // the L-BFGS memory pointing the wrong way. While penalties remain and a run still improved the
  // cost, restart from its result with a fresh memory, within the iteration and time budgets.
  ceres::GradientProblemSolver::Summary ceres_summary;
  int iterations_left = options_.max_iterations;
  double time_left = options_.max_solver_time_s;
  double previous = std::numeric_limits<double>::infinity();
  for (int run = 0; run < 4 && iterations_left > 0 && time_left > 0.0; ++run) {
    solver_options.max_num_iterations = iterations_left;
    solver_options.max_solver_time_in_seconds = time_left;
    ceres::Solve(solver_options, gradient_problem, x.data(), &ceres_summary);
    summary->iterations += static_cast<int>(ceres_summary.iterations.size()) - 1;
    iterations_left -= std::max(1, static_cast<int>(ceres_summary.iterations.size()) - 1);
    time_left -= ceres_summary.total_time_in_seconds;
    if (ceres_summary.termination_type == ceres::FAILURE || ceres_summary.termination_type == ceres::NO_CONVERGENCE) {
      break;
    }
    CostTerms now;
    layout.unpack(x.data(), &q, &T);
    cost.evaluate(q, T, nullptr, nullptr, &now);
    const double penalties = now.state + now.collision + now.nonholonomic + now.extra;
    if (penalties < 1e-3 || now.total > previous * (1.0 - 1e-3)) break;
    previous = now.total;
  }

  switch (ceres_summary.termination_type) {
    case ceres::CONVERGENCE:
    case ceres::USER_SUCCESS:
      summary->status = RefinerStatus::kConverged;
      break;
    case ceres::NO_CONVERGENCE:
      summary->status = RefinerStatus::kNoConvergence;
      break;
    default:
      summary->status = RefinerStatus::kFailure;
      break;
  }
  summary->message = ceres_summary.message;
  summary->cost_evaluations = evaluations;

  layout.unpack(x.data(), &result->waypoints, &result->durations);
  cost.evaluate(result->waypoints, result->durations, nullptr, nullptr, &summary->final);
  if (!std::isfinite(summary->final.total)) {
    summary->status = RefinerStatus::kFailure;
    summary->message = "non-finite cost at the solution";
  }
  result->pieces = to_pieces(cost.minco(), problem.modes, problem.directions);
  summary->time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace tabv::planner
