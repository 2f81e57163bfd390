// Planner facade: search -> refine -> verify with retries (see planner.hpp).
#include "tabv/planner/planner.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace tabv::planner {
namespace {

using Vec3 = Eigen::Vector3d;

Vec3 Heading(double psi) { return Vec3(std::cos(psi), std::sin(psi), 0.0); }

bool IsInputError(SearchStatus s) {
  switch (s) {
    case SearchStatus::kEmptyMap:
    case SearchStatus::kInvalidStart:
    case SearchStatus::kInvalidGoal:
    case SearchStatus::kStartOutsideMap:
    case SearchStatus::kGoalOutsideMap:
    case SearchStatus::kStartInCollision:
    case SearchStatus::kGoalInCollision:
      return true;
    default:
      return false;
  }
}

}  // namespace

const char* ToString(PlanStatus status) {
  switch (status) {
    case PlanStatus::kSuccess:
      return "success";
    case PlanStatus::kAtGoal:
      return "at_goal";
    case PlanStatus::kInvalidInput:
      return "invalid_input";
    case PlanStatus::kNoPath:
      return "no_path";
    case PlanStatus::kRefineFailed:
      return "refine_failed";
    case PlanStatus::kInfeasible:
      return "infeasible";
  }
  return "unknown";
}

std::vector<RefinerProblem> make_refiner_problems(const std::vector<PathPoint>& path, const StartState& start,
                                                  const Goal& goal, double ground_z, double rest_accel,
                                                  double time_scale, int primitives_per_piece) {
  std::vector<RefinerProblem> problems;
  const int n = static_cast<int>(path.size());
  if (n < 2) return problems;
  // Cusps: a stop between two terrestrial primitives of opposite direction.
  std::vector<int> cuts{0};
  for (int k = 1; k + 1 < n; ++k) {
    const PathPoint& a = path[static_cast<std::size_t>(k)];
    const PathPoint& b = path[static_cast<std::size_t>(k + 1)];
    if (a.piece_mode == Mode::kTerrestrial && b.piece_mode == Mode::kTerrestrial && a.direction != b.direction) {
      cuts.push_back(k);
    }
  }
  cuts.push_back(n - 1);
  for (std::size_t s = 0; s + 1 < cuts.size(); ++s) {
    const int i0 = cuts[s], i1 = cuts[s + 1];
    // Pieces: runs of primitives of one mode and direction, each split into groups of about
    // primitives_per_piece (as even as the run allows); a group ends at its last primitive's end.
    std::vector<int> ends;  // path index where each piece ends
    for (int k = i0 + 1; k <= i1;) {
      const PathPoint& first = path[static_cast<std::size_t>(k)];
      int run_end = k;
      while (run_end + 1 <= i1 && path[static_cast<std::size_t>(run_end + 1)].piece_mode == first.piece_mode &&
             path[static_cast<std::size_t>(run_end + 1)].direction == first.direction) {
        ++run_end;
      }
      const int run = run_end - k + 1;
      const int groups = (run + primitives_per_piece - 1) / primitives_per_piece;
      for (int g = 1; g <= groups; ++g) ends.push_back(k - 1 + (run * g + groups - 1) / groups);
      k = run_end + 1;
    }
    const int m = static_cast<int>(ends.size());
    RefinerProblem pb;
    pb.waypoints.resize(3, m - 1);
    pb.durations.resize(m);
    int begin = i0;
    for (int k = 0; k < m; ++k) {
      const int end = ends[static_cast<std::size_t>(k)];
      const PathPoint& pt = path[static_cast<std::size_t>(end)];
      double duration = 0.0;
      for (int j = begin + 1; j <= end; ++j) duration += path[static_cast<std::size_t>(j)].duration_s;
      begin = end;
      pb.durations[k] = duration * time_scale;
      pb.modes.push_back(pt.piece_mode);
      pb.directions.push_back(pt.direction);
      if (k + 1 < m) {
        Vec3 q = pt.p_W;
        if (pt.mode == Mode::kTerrestrial) q.z() = ground_z;
        pb.waypoints.col(k) = q;
      }
    }
    const int eta_first = pb.directions.front();
    const int eta_last = pb.directions.back();
    // Head.
    if (i0 == 0) {
      pb.head.col(0) = start.p_W;
      if (start.mode == Mode::kTerrestrial) {
        pb.head(2, 0) = ground_z;
        pb.head.col(1) = start.speed_mps * Heading(start.heading_rad);
        // At rest the heading of eq. 8 is defined by the acceleration: along the start heading.
        pb.head.col(2) = std::abs(start.speed_mps) < 1e-3 ? eta_first * rest_accel * Heading(start.heading_rad)
                                                          : Vec3::Zero().eval();
      } else {
        pb.head.col(1) = start.v_W;
        pb.head.col(2) = start.a_W;
      }
    } else {
      const PathPoint& cusp = path[static_cast<std::size_t>(i0)];
      pb.head.col(0) = Vec3(cusp.p_W.x(), cusp.p_W.y(), ground_z);
      pb.head.col(1).setZero();
      pb.head.col(2) = eta_first * rest_accel * Heading(cusp.heading_rad);
    }
    // Tail.
    const PathPoint& last = path[static_cast<std::size_t>(i1)];
    pb.tail.col(1).setZero();
    if (i1 == n - 1) {
      pb.tail.col(0) = goal.p_W;
      if (last.mode == Mode::kTerrestrial) {
        pb.tail(2, 0) = ground_z;
        // Arrive at rest decelerating along the goal heading: the heading of eq. 8 there is the goal's.
        pb.tail.col(2) = -eta_last * rest_accel * Heading(goal.heading_rad);
      } else {
        pb.tail.col(2).setZero();
      }
    } else {
      pb.tail.col(0) = Vec3(last.p_W.x(), last.p_W.y(), ground_z);
      pb.tail.col(2) = -eta_last * rest_accel * Heading(last.heading_rad);
    }
    problems.push_back(std::move(pb));
  }
  return problems;
}

Planner::Planner(const PlannerLimits& limits, const SearchParams& search, const RefinerOptions& refiner,
                 const VerifyParams& verify, const RetryParams& retry, const model::VehicleParams& vehicle,
                 const model::FlatnessParams& flatness, CostVariant cost)
    : limits_(limits),
      search_params_(search),
      refiner_options_(refiner),
      verify_params_(verify),
      retry_(retry),
      vehicle_(vehicle),
      flatness_(flatness),
      cost_(std::move(cost)),
      ground_z_(limits.ground_height_m + vehicle.contact_height_m()) {
  std::string error;
  if (!verify_params_.IsValid(&error)) throw std::invalid_argument("Planner: VerifyParams." + error);
  if (retry_.max_attempts < 1 || retry_.max_attempts > 4) {
    throw std::invalid_argument("Planner: RetryParams.max_attempts: must be in [1, 4]");
  }
  // The search and refiner constructors validate the rest.
  KinodynamicSearch check_search(search_params_, limits_, vehicle_);
  MincoRefiner check_refiner(refiner_options_, limits_, vehicle_);
  (void)check_search;
  (void)check_refiner;
}

PlanResult Planner::Plan(const StartState& start, const Goal& goal, const DistanceField* field) const {
  PlanResult result;
  std::string last_reason;
  PlanStatus last_failure = PlanStatus::kRefineFailed;
  std::vector<RefinerProblem> refined;  // attempt 0's problems with the refined q and T (for attempt 1)
  for (int attempt = 0; attempt < retry_.max_attempts; ++attempt) {
    result.attempts = attempt + 1;
    // Search on attempts 0 and 3 (3: a wider clearance gives another seed path).
    if (attempt == 0 || attempt == 3) {
      PlannerLimits search_limits = limits_;
      if (attempt == 3) search_limits.safety_distance_m += retry_.reseed_clearance_m;
      const KinodynamicSearch search(search_params_, search_limits, vehicle_);
      result.search = search.Search(start, goal, field);
      result.frontend_s += result.search.time_s;
      const double narrow = limits_.vehicle_radius_m + retry_.narrow_clearance_margin_m;
      if (attempt == 0 && result.search.status == SearchStatus::kNoPath && narrow < limits_.safety_distance_m) {
        search_limits.safety_distance_m = narrow;
        const KinodynamicSearch narrow_search(search_params_, search_limits, vehicle_);
        SearchSummary second = narrow_search.Search(start, goal, field);
        result.frontend_s += second.time_s;
        if (second.ok()) {
          result.search = std::move(second);
          result.attempt_reasons.push_back("no path at d_s: searched at the radius + narrow_clearance_margin_m");
        }
      }
      if (!result.search.ok()) {
        if (attempt == 0) {
          result.status = IsInputError(result.search.status) ? PlanStatus::kInvalidInput : PlanStatus::kNoPath;
          result.message = std::string(ToString(result.search.status)) + ": " + result.search.message;
          return result;
        }
        last_reason = "reseeded search: " + std::string(ToString(result.search.status));
        result.attempt_reasons.push_back(last_reason);
        break;
      }
      if (result.search.path.size() < 2) {
        result.status = PlanStatus::kAtGoal;
        result.message = "the start already satisfies the goal";
        return result;
      }
    }
    std::vector<model::TrajectoryPiece> pieces;
    if (attempt == 1) {
      // Re-time attempt 0's result: same waypoints, longer durations, one MINCO solve per stretch.
      if (refined.empty()) continue;
      const auto t0 = std::chrono::steady_clock::now();
      for (const RefinerProblem& pb : refined) {
        MincoS3 minco;
        minco.set_conditions(pb.head, pb.tail, static_cast<int>(pb.durations.size()));
        minco.set_parameters(pb.waypoints, pb.durations * retry_.retime_scale);
        const std::vector<model::TrajectoryPiece> stretch = to_pieces(minco, pb.modes, pb.directions);
        pieces.insert(pieces.end(), stretch.begin(), stretch.end());
      }
      result.backend_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    } else {
      RefinerOptions options = refiner_options_;
      // The relaxed attempt: twice the iterations and one primitive per piece (the search path's
      // own waypoints: where the merged pieces cut a corner into d_s, this keeps to the path).
      if (attempt == 2) {
        options.max_iterations *= 2;
        options.primitives_per_piece = 1;
      }
      const MincoRefiner refiner(options, limits_, vehicle_, cost_);
      const double scale = attempt == 2 ? retry_.relaxed_time_scale : 1.0;
      std::vector<RefinerProblem> problems = make_refiner_problems(
          result.search.path, start, goal, ground_z_, options.rest_accel_mps2, scale, options.primitives_per_piece);
      bool ok = true;
      for (RefinerProblem& pb : problems) {
        RefinerResult rr;
        refiner.Refine(pb, *field, &rr, &result.refine);
        result.backend_s += result.refine.time_s;
        if (result.refine.status == RefinerStatus::kInvalidInput || result.refine.status == RefinerStatus::kFailure) {
          ok = false;
          last_reason = "refinement " + std::string(ToString(result.refine.status)) + ": " + result.refine.message;
          result.attempt_reasons.push_back(last_reason);
          break;
        }
        pieces.insert(pieces.end(), rr.pieces.begin(), rr.pieces.end());
        pb.waypoints = rr.waypoints;
        pb.durations = rr.durations;
      }
      if (!ok) continue;
      if (attempt == 0) refined = problems;
    }
    std::shared_ptr<const model::Trajectory> trajectory;
    try {
      trajectory = std::make_shared<const model::Trajectory>(pieces, model::YawPolicy::kAlongVelocity,
                                                             start.heading_rad, vehicle_, flatness_);
    } catch (const std::invalid_argument& e) {
      last_reason = std::string("refined pieces rejected: ") + e.what();
      result.attempt_reasons.push_back(last_reason);
      continue;
    }
    result.verify = verify(*trajectory, *field, limits_, ground_z_, verify_params_);
    if (result.verify.ok) {
      result.status = PlanStatus::kSuccess;
      result.trajectory = std::move(trajectory);
      result.message = attempt == 0 ? "" : "accepted on attempt " + std::to_string(attempt + 1);
      return result;
    }
    last_failure = PlanStatus::kInfeasible;
    last_reason = "verification: " + result.verify.reason;
    result.attempt_reasons.push_back(attempt == 1 ? last_reason
                                                  : last_reason + " (" + result.refine.BriefReport() + ")");
  }
  result.status = last_failure;
  result.message = last_reason;
  return result;
}

}  // namespace tabv::planner
