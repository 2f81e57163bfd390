#include "tabv/nmpc/hold_reference.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace tabv {
namespace nmpc {
namespace {

// The heading of an estimate whose position and attitude (and, with `velocity`, velocity) are
// usable; throws std::invalid_argument naming `who` otherwise.
double usable_heading(const StateEstimate& estimate, bool velocity, const char* who) {
  const model::State& x = estimate.x;
  const Eigen::Vector4d q = x.segment<4>(model::kQuat);
  if (!x.segment<3>(model::kPos).allFinite() || (velocity && !x.segment<3>(model::kVel).allFinite()) ||
      !q.allFinite() || q.norm() < 1e-6) {
    throw std::invalid_argument(std::string(who) + ": the estimate's position" + (velocity ? ", velocity" : "") +
                                " or quaternion is not usable");
  }
  const Eigen::Vector4d qn = q.normalized();
  return model::yaw_rad_of_quaternion(qn(0), qn(1), qn(2), qn(3));
}

}  // namespace

HoldReference::HoldReference(const model::FlatnessMap& flatness, const StateEstimate& estimate) {
  const model::State& x = estimate.x;
  const double psi = usable_heading(estimate, false, "HoldReference");
  model::FlatOutput in;
  in.p_W = x.segment<3>(model::kPos);
  in.mode = estimate.mode;
  in.heading = model::HeadingSource::kGiven;
  in.psi_rad = psi;
  in.psi_hint_rad = in.psi_rad;  // the terrestrial map holds the hint when the vehicle stands still
  model::FlatState out;
  flatness.evaluate(in, &out);
  point_.x = out.x;
  point_.u = out.u;
  point_.mode = estimate.mode;
  if (!point_.x.allFinite() || !point_.u.allFinite()) {
    throw std::invalid_argument("HoldReference: the flatness map gave a non-finite hold state");
  }
}

std::shared_ptr<const model::Trajectory> stop_trajectory(const StateEstimate& estimate,
                                                         const model::VehicleParams& vehicle,
                                                         const model::FlatnessParams& flatness, double max_decel_mps2,
                                                         double min_duration_s) {
  const model::State& x = estimate.x;
  const double psi = usable_heading(estimate, true, "stop_trajectory");
  if (!(max_decel_mps2 > 0.0) || !(min_duration_s > 0.0)) {
    throw std::invalid_argument("stop_trajectory: max_decel_mps2 and min_duration_s must be > 0");
  }
  const bool ground = estimate.mode == model::Mode::kTerrestrial;
  Eigen::Vector3d v0 = x.segment<3>(model::kVel);
  if (ground) {  // on its wheels the vehicle moves along its heading only: the rest is slip
    const Eigen::Vector3d heading(std::cos(psi), std::sin(psi), 0.0);
    v0 = v0.dot(heading) * heading;
  }
  double T = std::max(1.5 * v0.norm() / max_decel_mps2, min_duration_s);
  // In the air the stop sinks by v0_z T / 2: not below the wheels' contact height plus a margin
  // (a shorter, harder stop instead; from below that height, the shortest one).
  constexpr double kGroundMarginM = 0.05;
  const double room_m = x(model::kPos + 2) - vehicle.contact_height_m() - kGroundMarginM;
  if (!ground && v0.z() < 0.0 && x(model::kPos + 2) + 0.5 * v0.z() * T < vehicle.contact_height_m() + kGroundMarginM) {
    T = std::max(2.0 * std::max(room_m, 0.0) / -v0.z(), min_duration_s);
  }
  model::TrajectoryPiece piece;
  piece.duration_s = T;
  piece.mode = estimate.mode;
  const Eigen::Vector3d p0 = x.segment<3>(model::kPos);
  // p(tau) = p0 + v0 tau - v0 tau^3 / T^2 + v0 tau^4 / (2 T^3).
  piece.coeffs[0] = p0;
  piece.coeffs[1] = v0;
  piece.coeffs[3] = -v0 / (T * T);
  piece.coeffs[4] = v0 / (2.0 * T * T * T);
  if (ground) {
    for (auto& c : piece.coeffs) c.z() = 0.0;
    piece.coeffs[0].z() = vehicle.contact_height_m();
    piece.direction = v0.head<2>().dot(Eigen::Vector2d(std::cos(psi), std::sin(psi))) < 0.0 ? -1 : 1;  // eta
  }
  return std::make_shared<const model::Trajectory>(
      std::vector<model::TrajectoryPiece>{piece},
      ground ? model::YawPolicy::kAlongVelocity : model::YawPolicy::kConstant, psi, vehicle, flatness);
}

void HoldReference::Evaluate(double /*t_s*/, ReferencePoint* out) const { *out = point_; }

}  // namespace nmpc
}  // namespace tabv
