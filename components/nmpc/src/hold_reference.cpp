#include "tabv/nmpc/hold_reference.hpp"

#include <cmath>
#include <stdexcept>

namespace tabv {
namespace nmpc {

double heading_of_quaternion(double qw, double qx, double qy, double qz) {
  // x_B = R e1; its ground-plane direction is (R_00, R_10).
  return std::atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz));
}

HoldReference::HoldReference(const model::FlatnessMap& flatness, const StateEstimate& estimate) {
  const model::State& x = estimate.x;
  const Eigen::Vector4d q = x.segment<4>(model::kQuat);
  if (!x.segment<3>(model::kPos).allFinite() || !q.allFinite() || q.norm() < 1e-6) {
    throw std::invalid_argument("HoldReference: the estimate's position or quaternion is not usable");
  }
  const Eigen::Vector4d qn = q.normalized();
  model::FlatOutput in;
  in.p_W = x.segment<3>(model::kPos);
  in.mode = estimate.mode;
  in.heading = model::HeadingSource::kGiven;
  in.psi_rad = heading_of_quaternion(qn(0), qn(1), qn(2), qn(3));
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

void HoldReference::Evaluate(double /*t_s*/, ReferencePoint* out) const { *out = point_; }

}  // namespace nmpc
}  // namespace tabv
