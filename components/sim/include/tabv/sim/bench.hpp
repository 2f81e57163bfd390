#pragma once
/// The simulator benchmark behind `tabv bench sim` (and build/bin/bench_sim).
#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>

namespace tabv::sim {

struct SimBenchOptions {
  /// World for both runs (the issue asks for the 50 x 50 m forest).
  std::string world_path;
  std::uint64_t seed = 1;
  /// Simulated seconds per real-time-factor run; each run is repeated and the median kept.
  double duration_s = 10.0;
  int repeats = 3;
  /// Depth frames rendered at random poses for the per-frame timing.
  int depth_frames = 300;
};

/// Runs the benchmark and returns
///   {"rtf_dynamics": .., "rtf_with_depth": .., "depth_frame_ms": {"median": .., "p95": ..}, ...}
/// rtf_dynamics: physics + IMU + odometry + rotor speeds at 1 kHz, no camera;
/// rtf_with_depth: the same plus the depth camera (160 x 120) at 15 Hz;
/// the vehicle drives on the ground through the forest under a simple attitude-hold loop.
/// Throws std::runtime_error if the world cannot be loaded.
nlohmann::json run_sim_benchmark(const SimBenchOptions& options);

}  // namespace tabv::sim
