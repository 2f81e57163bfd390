#pragma once
/// @file
/// Output of the control benchmark: the JSON object of one run, the SVG plot of one run (reference
/// and actual path from above, tracking error over time, and height over time for the 3-D case;
/// hand-written SVG 1.1, readable in any browser) and the text table metric | paper | nmpc | cascaded.

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "tabv/baseline/bench/control_bench.hpp"

namespace tabv::baseline::bench {

/// The paper's figures for a case (Figs. 6 and 7): RMSE of the NMPC and of the previous controller
/// (the 3-D case has no baseline figure).
struct PaperFigures {
  std::optional<double> nmpc_rmse_m;
  std::optional<double> cascaded_rmse_m;
  double max_speed_mps = 0.0;
  double max_accel_mps2 = 0.0;
};
PaperFigures PaperFor(CaseId id);

/// JSON object of one run: the fields (rmse_m, max_error_m, lateral_slip_max_mps,
/// mode_switches, crashed, solve_ms {median, p99}) plus the case, the controller, the seed, the
/// mismatch, the landing figures and the reference's scale.
nlohmann::json RunToJson(const RunConfig& config, const BenchCase& bench_case, const RunRecord& record,
                         const Metrics& metrics);

/// SVG document of one run.
std::string RunToSvg(const RunConfig& config, const BenchCase& bench_case, const RunRecord& record,
                     const Metrics& metrics);

/// The table metric | paper | nmpc | cascaded; a controller that did not run shows "-".
std::string MetricsTable(CaseId id, const Metrics* nmpc, const Metrics* cascaded);

}  // namespace tabv::baseline::bench
