#pragma once
/// @file
/// The planner facade: kinodynamic search -> MINCO refinement -> verification, with retries.
///
/// Attempts, each checked by verify() (the first that passes is returned):
///   0. refine the search path with its own time allocation;
///   1. re-time attempt 0: the same waypoints with every duration times retime_scale (one MINCO solve,
///      no optimisation). Slower is the usual cure of a bound overshot between penalty samples;
///   2. refine the search path again with its durations times relaxed_time_scale (a relaxed
///      allocation), twice the iterations and one primitive per piece (the path's own waypoints);
///   3. search again with the clearance widened by reseed_clearance_m (another seed path), refine.
/// If the search of attempt 0 finds no path (open set exhausted) and d_s is above the vehicle radius,
/// it searches once more keeping only radius + narrow_clearance_margin_m (a vehicle that is already
/// closer than d_s to obstacles, e.g. in a gap it was planned through, can get out; the refinement
/// still pushes towards d_s and verify() still asks for the radius).
/// If nothing passes, the result is a failure with the reason of the last attempt and no trajectory.
/// The path is cut at cusps (a stop where the driving direction changes, only with allow_reverse):
/// each stretch is refined with rest conditions at its ends and the pieces are concatenated.

#include <memory>
#include <string>
#include <vector>

#include "tabv/model/trajectory.hpp"
#include "tabv/model/vehicle_params.hpp"
#include "tabv/planner/distance_field.hpp"
#include "tabv/planner/kinodynamic_search.hpp"
#include "tabv/planner/minco_refiner.hpp"
#include "tabv/planner/planner_params.hpp"
#include "tabv/planner/verify.hpp"

namespace tabv::planner {

/// Retry policy of the facade.
struct RetryParams {
  int max_attempts = 4;             ///< 1..4, see the file comment
  double retime_scale = 1.15;       ///< duration factor of attempt 1
  double relaxed_time_scale = 1.5;  ///< duration factor of attempt 2
  double reseed_clearance_m = 0.2;  ///< extra search clearance of attempt 3
  /// Search clearance above the vehicle radius of the narrow search after "no path" (see above).
  double narrow_clearance_margin_m = 0.1;

  template <class V>
  void visit(V& v) {
    v("max_attempts", max_attempts, {"", 1, 4, "attempts: refined, re-timed, relaxed times, new seed path"});
    v("retime_scale", retime_scale, {"", 1.0, 10.0, "duration factor of the re-timed attempt"});
    v("relaxed_time_scale", relaxed_time_scale, {"", 1.0, 10.0, "duration factor of the relaxed attempt"});
    v("reseed_clearance_m", reseed_clearance_m, {"m", 0.0, 5.0, "extra search clearance of the reseeded attempt"});
    v("narrow_clearance_margin_m", narrow_clearance_margin_m,
      {"m", 0.0, 5.0, "clearance above the radius of the search after 'no path'"});
  }
};

/// How a plan ended.
enum class PlanStatus {
  kSuccess,
  kAtGoal,        ///< start already satisfies the goal: nothing to plan
  kInvalidInput,  ///< see search.status / message (empty map, NaN heading, outside map, in collision)
  kNoPath,        ///< the front end found no path
  kRefineFailed,  ///< the back end failed on every attempt
  kInfeasible,    ///< trajectories were found but none passed verify(); message has the reason
};
const char* ToString(PlanStatus status);

struct PlanResult {
  PlanStatus status = PlanStatus::kNoPath;
  std::string message;
  int attempts = 0;
  std::vector<std::string> attempt_reasons;             ///< why each rejected attempt was rejected
  SearchSummary search;                                 ///< last search
  RefinerSummary refine;                                ///< last refinement (of the last stretch)
  VerifyReport verify;                                  ///< last verification
  std::shared_ptr<const model::Trajectory> trajectory;  ///< null unless kSuccess
  double frontend_s = 0.0;                              ///< total search time over attempts
  double backend_s = 0.0;                               ///< total refinement time over attempts
  bool ok() const { return status == PlanStatus::kSuccess; }
};

class Planner {
 public:
  /// Throws std::invalid_argument for invalid params. cost: the refiner's cost (the paper's by
  /// default; the RA-L 2022 baseline of components/baseline passes its own).
  Planner(const PlannerLimits& limits, const SearchParams& search, const RefinerOptions& refiner,
          const VerifyParams& verify, const RetryParams& retry, const model::VehicleParams& vehicle,
          const model::FlatnessParams& flatness = model::FlatnessParams(), CostVariant cost = CostVariant());

  PlanResult Plan(const StartState& start, const Goal& goal, const DistanceField* field) const;

  double ground_body_height_m() const { return ground_z_; }

 private:
  PlannerLimits limits_;
  SearchParams search_params_;
  RefinerOptions refiner_options_;
  VerifyParams verify_params_;
  RetryParams retry_;
  model::VehicleParams vehicle_;
  model::FlatnessParams flatness_;
  CostVariant cost_;
  double ground_z_;
};

/// The refinement problems of a search path: one per stretch between cusps, with the head and tail
/// conditions of the start, the goal and the stops (time_scale multiplies the durations). Up to
/// primitives_per_piece consecutive primitives of one mode and direction make one piece.
std::vector<RefinerProblem> make_refiner_problems(const std::vector<PathPoint>& path, const StartState& start,
                                                  const Goal& goal, double ground_body_height_m, double rest_accel_mps2,
                                                  double time_scale, int primitives_per_piece = 1);

}  // namespace tabv::planner
