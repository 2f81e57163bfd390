#pragma once
/// @file
/// The paper's control benchmarks (Sec. VI-B, Figs. 6 and 7) in the full simulator: a case (one of
/// the two lemniscates), a controller (NMPC + INDI, or the cascaded baseline), a seed and an optional
/// plant mismatch go in; a run record (what the vehicle did) and its metrics come out.
///
/// Back-ends, one interface:
///  - direct: the Simulator, the controller and INDI called in-process in one thread, in lockstep by
///    construction. Simulator step 1 ms; every step's IMU sample goes to INDI (or the cascaded inner
///    loops); every odometry sample (200 Hz) to the NMPC (or the cascaded outer loop); a command
///    computed from a sample acts from the next step on. Deterministic per seed.
///  - graph: the same case through the DDS graph (config/bench/control_*.yaml); see graph_backend.hpp.
///
/// Metrics (computed from the run record, the same for both back-ends):
///   rmse_m              paper eq. 38 over the odometry samples of the trajectory's time span
///   max_error_m         largest |p - p_ref| over the same samples
///   lateral_slip_max_mps  largest |v . y_B| while a wheel touches the ground
///   mode_switches       changes of the plant's contact state (ground <-> air) that last >= 50 ms
///   crashed             the frame or a rotor hit the ground, tilt > 80 deg, |p - p_ref| > 3 m, or
///                       non-finite state
///   solve_ms            controller computation per odometry tick (NMPC: feedback + preparation;
///                       cascaded: the outer loop), median and p99, wall clock
///   landing_bounce_m    largest height above the contact height within 1 s after each touchdown
///   touchdown_thrust_max_mg  largest collective thrust command within [-0.3, +0.5] s of a touchdown,
///                       in units of m g

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tabv/baseline/bench/lemniscate.hpp"
#include "tabv/baseline/cascaded_params.hpp"
#include "tabv/indi/indi_params.hpp"
#include "tabv/model/trajectory.hpp"
#include "tabv/model/vehicle_params.hpp"
#include "tabv/nmpc/nmpc_params.hpp"
#include "tabv/sim/sim_params.hpp"

namespace tabv::baseline::bench {

enum class CaseId { kLemniscate2d, kLemniscate3d };
enum class ControllerId { kNmpc, kCascaded };
enum class Backend { kDirect, kGraph };

const char* ToString(CaseId id);        ///< "lemniscate2d" / "lemniscate3d"
const char* ToString(ControllerId id);  ///< "nmpc" / "cascaded"
const char* ToString(Backend backend);  ///< "direct" / "graph"
/// Parsers; throw std::invalid_argument naming the accepted values.
CaseId ParseCase(const std::string& text);
ControllerId ParseController(const std::string& text);
Backend ParseBackend(const std::string& text);

/// Plant mismatch of the benchmark (applied to the simulator only; the controllers keep the nominal
/// VehicleParams).
struct Mismatch {
  double mass_scale = 1.0;     ///< true mass / nominal
  double inertia_scale = 1.0;  ///< true inertia / nominal (every axis)
  /// Centre-of-mass offset along x_B (forward), m; com_y_m, com_z_m along y_B, z_B.
  Eigen::Vector3d com_offset_B_m = Eigen::Vector3d::Zero();
  double motor_tau_scale = 1.0;  ///< true motor time constants (up and down) / nominal
  bool any() const;
  /// "mass=1.1,com_m=0.01,motor_tau=1.5" style text of the non-default entries ("none" if none).
  std::string ToString() const;
};

/// Parses "mass=1.1,com_m=0.01,motor_tau=1.5" (keys: mass, inertia, com_m (= com_x_m), com_x_m,
/// com_y_m, com_z_m, motor_tau). Throws std::invalid_argument naming the bad entry.
Mismatch ParseMismatch(const std::string& text);

/// Sensor noise of the benchmark (motion-capture odometry as in the paper's experiments; the IMU and
/// rotor-speed noise are the simulator's defaults, ADIS16448 and 20 rpm).
struct NoiseSpec {
  double odometry_position_sigma_m = 0.001;
  double odometry_velocity_sigma_mps = 0.01;
  double odometry_attitude_sigma_rad = 0.002;
  double odometry_angular_velocity_sigma_radps = 0.01;
};

/// One benchmark run's configuration.
struct RunConfig {
  CaseId case_id = CaseId::kLemniscate2d;
  ControllerId controller = ControllerId::kNmpc;
  Backend backend = Backend::kDirect;
  std::uint64_t seed = 1;
  Mismatch mismatch;
  NoiseSpec noise;
  /// Number of lemniscate lobes (0: the case's own, 4 for 2-D and 5 for 3-D). Short CI runs use 2
  /// (2-D: one lap at the limits) and 3 (3-D: one takeoff and one landing); the 3-D case needs an odd
  /// number so that it ends on the ground.
  int lobes = 0;
  /// Run only the first this many seconds of the trajectory (<= 0: all of it).
  double trajectory_limit_s = 0.0;
  double settle_s = 1.0;         ///< time at the start point before the trajectory starts (rotors spin up)
  double tail_s = 1.0;           ///< time after the trajectory's end (held at its end point)
  model::VehicleParams vehicle;  ///< nominal vehicle (controllers); the plant applies the mismatch
  nmpc::NmpcParams nmpc;
  indi::IndiParams indi;
  CascadedParams cascaded;
  sim::SimParams sim;  ///< depth camera off, odometry noise from `noise` (set by MakeRunConfig)
  /// Graph back-end only: the graph file (default: config/bench/control_<controller>.yaml).
  std::string graph_file;
};

/// A config with the benchmark's defaults for a case and a controller.
RunConfig MakeRunConfig(CaseId case_id, ControllerId controller);

/// The case's lemniscate and its trajectory (as the planner would send it).
struct BenchCase {
  std::shared_ptr<const Lemniscate> lemniscate;
  std::shared_ptr<const model::Trajectory> trajectory;
  /// Trajectory time the run evaluates (the whole trajectory, or the limit).
  double evaluated_duration_s = 0.0;
};
BenchCase MakeCase(const RunConfig& config);

/// What the vehicle did, at the odometry rate (both back-ends fill it the same way).
struct RunRecord {
  std::vector<double> t_s;                ///< clock time of the sample
  std::vector<double> traj_t_s;           ///< trajectory time (t - settle_s)
  std::vector<Eigen::Vector3d> p_W;       ///< vehicle position (true state where available)
  std::vector<Eigen::Vector3d> p_ref_W;   ///< reference position at the same time
  std::vector<char> on_ground;            ///< plant contact
  std::vector<char> ref_aerial;           ///< reference mode aerial
  std::vector<double> lateral_speed_mps;  ///< |v . y_B| (only meaningful on the ground)
  std::vector<double> thrust_cmd_max_N;   ///< largest collective thrust command since the last sample
  std::vector<double> solve_ms;           ///< controller time of this tick
  bool crashed = false;
  std::string crash_reason;
  int controller_mode_switches = 0;  ///< the cascaded controller's hard switches (NMPC: reference changes)
  int fallback_ticks = 0;            ///< NMPC ticks with a fallback command
  int sim_commands_clamped = 0;
  double wall_time_s = 0.0;
};

struct SolveStats {
  double median = 0.0;
  double p99 = 0.0;
};

/// The metrics (see the file comment) plus a few extras for the report.
struct Metrics {
  double rmse_m = 0.0;
  double max_error_m = 0.0;
  double lateral_slip_max_mps = 0.0;
  int mode_switches = 0;
  bool crashed = false;
  std::string crash_reason;
  SolveStats solve_ms;
  double landing_bounce_m = 0.0;
  double touchdown_thrust_max_mg = 0.0;
  int samples = 0;
};

/// Runs one benchmark (direct or graph back-end as config.backend says). Throws std::runtime_error
/// if the run cannot be set up (e.g. the graph back-end's components are missing).
RunRecord Run(const RunConfig& config, const BenchCase& bench_case);
/// The direct back-end.
RunRecord RunDirect(const RunConfig& config, const BenchCase& bench_case);
/// The graph back-end (config/bench/control_<controller>.yaml through DDS, see graph_backend.cpp).
/// Throws std::runtime_error if the graph cannot be built or the run does not finish.
RunRecord RunGraph(const RunConfig& config, const BenchCase& bench_case);
/// True when this build has the graph back-end (the DDS components and the graph files).
bool GraphBackendAvailable();

Metrics ComputeMetrics(const RunRecord& record, const RunConfig& config, const BenchCase& bench_case);

/// Median (and the 99th percentile) of a copy of values.
SolveStats ComputeSolveStats(std::vector<double> values);

}  // namespace tabv::baseline::bench
