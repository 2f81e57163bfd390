#include "tabv/sim/bench.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "tabv/model/allocation.hpp"
#include "tabv/model/vehicle_params.hpp"
#include "tabv/sim/random.hpp"
#include "tabv/sim/simulator.hpp"
#include "tabv/sim/world_file.hpp"

namespace tabv::sim {
namespace {

using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? 0.0 : (n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
}

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  if (v.empty()) return 0.0;
  const double pos = p * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1.0 - f) + v[i + 1] * f : v[i];
}

// Drives on the ground: holds a small forward pitch and a slow yaw rate with a PD attitude loop
// through the allocation (what a terrestrial controller would roughly do). Returns wall seconds.
double run_closed_loop(const model::VehicleParams& vehicle, const SimParams& params, const World& world,
                       std::uint64_t seed, double duration_s) {
  const Eigen::Vector2d start = world.info().start_xy_m.value_or(Eigen::Vector2d::Zero());
  Simulator sim(vehicle, params, world, seed, InitialState::on_ground(vehicle, start.x(), start.y(), 0.785));
  const model::Allocation allocation(vehicle);
  const Eigen::Vector3d J = vehicle.inertia_diag_kgm2;
  const long steps = std::lround(duration_s / params.timestep_s);
  const auto t0 = Clock::now();
  for (long k = 0; k < steps; ++k) {
    const TrueState& x = sim.true_state();
    const Eigen::Matrix3d R = x.q_WB.toRotationMatrix();
    const double roll = std::atan2(R(2, 1), R(2, 2));
    const double pitch = -std::asin(std::clamp(R(2, 0), -1.0, 1.0));
    const double pitch_ref = 0.08 * std::sin(0.2 * static_cast<double>(k) * params.timestep_s);
    Eigen::Vector4d u;
    u[0] = 0.5 * vehicle.hover_thrust_N();
    u[1] = J.x() * (100.0 * (0.0 - roll) - 20.0 * x.w_B.x());
    u[2] = J.y() * (100.0 * (pitch_ref - pitch) - 20.0 * x.w_B.y());
    u[3] = J.z() * 5.0 * (0.3 - x.w_B.z());
    model::AllocationResult alloc;
    const Eigen::Vector4d t = allocation.thrusts_from_wrench(u, &alloc);
    sim.set_rotor_thrust_command({t[0], t[1], t[2], t[3]});
    sim.step();
  }
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

nlohmann::json run_sim_benchmark(const SimBenchOptions& options) {
  const World world = load_world(options.world_path, options.seed);
  const model::VehicleParams vehicle;

  SimParams dyn;
  dyn.imu.rate_hz = 1000.0;
  dyn.odometry.rate_hz = 1000.0;
  dyn.rotor_speed.rate_hz = 1000.0;
  dyn.depth.enabled = false;
  SimParams with_depth = dyn;
  with_depth.depth.enabled = true;
  with_depth.depth.rate_hz = 15.0;

  std::vector<double> rtf_dyn;
  std::vector<double> rtf_depth;
  for (int r = 0; r < std::max(1, options.repeats); ++r) {
    rtf_dyn.push_back(options.duration_s / run_closed_loop(vehicle, dyn, world, options.seed, options.duration_s));
    rtf_depth.push_back(options.duration_s /
                        run_closed_loop(vehicle, with_depth, world, options.seed, options.duration_s));
  }

  // Per-frame depth time at random poses inside the forest (ground level to 2 m, any heading).
  DepthCamera camera(with_depth.depth, options.seed);
  DepthFrame frame;
  camera.prepare(&frame);
  Rng rng(options.seed, 77);
  const WorldBounds& b = world.info().bounds;
  std::vector<double> frame_ms;
  long valid = 0;
  for (int i = 0; i < options.depth_frames; ++i) {
    const Eigen::Vector3d p(rng.uniform(b.min_xy_m.x(), b.max_xy_m.x()), rng.uniform(b.min_xy_m.y(), b.max_xy_m.y()),
                            rng.uniform(0.12, 2.0));
    const Eigen::Quaterniond q(
        Eigen::AngleAxisd(rng.uniform(-3.141592653589793, 3.141592653589793), Eigen::Vector3d::UnitZ()) *
        Eigen::AngleAxisd(rng.uniform(-0.3, 0.3), Eigen::Vector3d::UnitY()));
    const auto t0 = Clock::now();
    camera.render(world, p, q, 0, &frame);
    frame_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    valid += frame.valid_points;
  }

  nlohmann::json j;
  j["rtf_dynamics"] = median(rtf_dyn);
  j["rtf_with_depth"] = median(rtf_depth);
  j["depth_frame_ms"] = {{"median", median(frame_ms)}, {"p95", percentile(frame_ms, 0.95)}};
  j["rtf_dynamics_runs"] = rtf_dyn;
  j["rtf_with_depth_runs"] = rtf_depth;
  j["world"] = world.name();
  j["obstacles"] = world.obstacles().size();
  j["timestep_s"] = dyn.timestep_s;
  j["integrator"] = to_string(dyn.integrator);
  j["sensor_rate_hz"] = dyn.imu.rate_hz;
  j["depth_rate_hz"] = with_depth.depth.rate_hz;
  j["depth_resolution"] = {with_depth.depth.width_px, with_depth.depth.height_px};
  j["depth_mean_valid_points"] = options.depth_frames > 0 ? static_cast<double>(valid) / options.depth_frames : 0.0;
  j["sim_duration_s"] = options.duration_s;
  j["repeats"] = std::max(1, options.repeats);
  return j;
}

}  // namespace tabv::sim
