#pragma once
/// Seeded random numbers whose sequences are the same on every standard library.
///
/// std::mt19937_64 is specified bit for bit by the standard, but the std distributions are not,
/// so the uniform and normal transforms are written here. Streams are derived from one seed and a
/// stream id, so that enabling one noise source does not change the numbers another one draws.
#include <cmath>
#include <cstdint>
#include <random>

namespace tabv::sim {

/// Every stream id of the simulator's random numbers, in one place so that no two sources share one.
namespace stream {
constexpr std::uint64_t kImu = 1;          ///< IMU noise (simulator.cpp)
constexpr std::uint64_t kOdometry = 2;     ///< odometry noise
constexpr std::uint64_t kRotorSpeed = 3;   ///< rotor-speed noise
constexpr std::uint64_t kDepth = 4;        ///< depth noise
constexpr std::uint64_t kPlantError = 5;   ///< the realistic plant's parameter errors (plant_effects.cpp)
constexpr std::uint64_t kWind = 6;         ///< gusts
constexpr std::uint64_t kVibration = 7;    ///< IMU vibration noise
constexpr std::uint64_t kForest = 101;     ///< a seeded forest's placement (world_file.cpp)
constexpr std::uint64_t kDropCloud = 201;  ///< the sim component's fault injection (drop_*_fraction)
constexpr std::uint64_t kDropImu = 202;
constexpr std::uint64_t kDropRotorSpeed = 203;
}  // namespace stream

/// SplitMix64 finaliser: a well-mixed 64-bit hash, used to derive stream seeds.
inline std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/// Deterministic generator: uniform in [0, 1) from the top 53 bits, normal by Box-Muller.
class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0, std::uint64_t stream = 0) : engine_(mix_seed(seed, stream)) {}

  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Standard normal (Box-Muller; the second value of each pair is kept for the next call).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1 = uniform();
    while (u1 <= 0.0) u1 = uniform();
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 6.283185307179586 * u2;  // 2 pi
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return r * std::cos(a);
  }
  /// Normal with standard deviation sigma (returns exactly 0 for sigma == 0, without drawing).
  double normal(double sigma) { return sigma == 0.0 ? 0.0 : sigma * normal(); }

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace tabv::sim
