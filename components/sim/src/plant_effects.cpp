#include "tabv/sim/plant_effects.hpp"

#include <algorithm>

namespace tabv::sim {
namespace {

constexpr std::uint64_t kPlantErrorStream = stream::kPlantError;  // random.hpp's table

}  // namespace

TruePlant draw_true_plant(const SimParams& params, std::uint64_t seed) {
  TruePlant plant;
  plant.mismatch = params.mismatch;
  const ParameterErrorParams& e = params.realistic.parameter_errors;
  if (params.plant != PlantProfile::kRealistic || !e.enabled) return plant;
  // Every number is drawn whatever the ranges, so that setting one range to 0 keeps the others.
  Rng rng(seed, kPlantErrorStream);
  for (double& scale : plant.rotor_thrust_scale) scale = 1.0 + rng.uniform(-1.0, 1.0) * e.rotor_thrust_error_max;
  Eigen::Vector3d inertia_error;
  for (int i = 0; i < 3; ++i) inertia_error[i] = rng.uniform(-1.0, 1.0) * e.inertia_error_max;
  const double distance = rng.uniform(e.com_offset_min_m, e.com_offset_max_m);
  const double angle = rng.uniform(0.0, 6.283185307179586);
  plant.mismatch.mass_scale *= 1.0 + e.mass_error;
  plant.mismatch.inertia_scale = plant.mismatch.inertia_scale.cwiseProduct(Eigen::Vector3d::Ones() + inertia_error);
  plant.mismatch.com_offset_B_m += Eigen::Vector3d(distance * std::cos(angle), 0.0, distance * std::sin(angle));
  return plant;
}

double ground_effect_thrust_ratio(double z, double radius, double max_ratio) {
  if (!(z > 0.25 * radius)) return max_ratio;
  const double q = radius / (4.0 * z);
  return std::min(max_ratio, 1.0 / (1.0 - q * q));
}

Eigen::Vector3d rotor_drag_B_N(const Eigen::Vector2d& coeff, double speed_rpm, double hover_speed_rpm,
                               const Eigen::Vector3d& v_air_B) {
  const double k = 0.25 * speed_rpm / hover_speed_rpm;
  return Eigen::Vector3d(-k * coeff.x() * v_air_B.x(), -k * coeff.y() * v_air_B.y(), 0.0);
}

double vibration_scale(const std::array<double, 4>& speed_rpm, double hover_speed_rpm) {
  const double mean = 0.25 * (speed_rpm[0] + speed_rpm[1] + speed_rpm[2] + speed_rpm[3]);
  const double r = mean / hover_speed_rpm;
  return r * r;
}

GaussMarkov3::GaussMarkov3(const Eigen::Vector3d& sigma, double tau, double dt, std::uint64_t seed)
    : sigma_(sigma), a_(std::exp(-dt / tau)), drive_(std::sqrt(1.0 - a_ * a_)), rng_(seed) {
  for (int i = 0; i < 3; ++i) value_[i] = rng_.normal(sigma_[i]);
}

const Eigen::Vector3d& GaussMarkov3::step() {
  for (int i = 0; i < 3; ++i) value_[i] = a_ * value_[i] + drive_ * rng_.normal(sigma_[i]);
  return value_;
}

}  // namespace tabv::sim
