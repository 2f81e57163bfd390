#pragma once
/// @file
/// Hold reference: stand still where the vehicle is. On the ground the wheels stay put with the body
/// level (pitch 0, thrust T_c of Sec. III-B); in the air the vehicle hovers. What the NMPC tracks
/// before the first trajectory arrives: with no reference the controller's safe command idles the
/// rotors on the ground, and a vehicle whose centre of mass is off the axle (every real one) then
/// tips over on its two passive wheels.

#include "tabv/model/flatness.hpp"
#include "tabv/nmpc/controller.hpp"
#include "tabv/nmpc/reference.hpp"

namespace tabv {
namespace nmpc {

/// A constant x_ref, u_ref: the flatness map (eqs. 5-9 in the air, 9-14 on the ground) at the
/// estimate's position with zero velocity and higher derivatives, heading psi of the estimate's
/// attitude and its measured mode. Terrestrial: p_z is the contact height (the flatness map's, not
/// the estimate's).
class HoldReference final : public Reference {
 public:
  /// Throws std::invalid_argument when the estimate's position or quaternion is not usable.
  HoldReference(const model::FlatnessMap& flatness, const StateEstimate& estimate);

  void Evaluate(double t_s, ReferencePoint* out) const override;

  const ReferencePoint& point() const { return point_; }

 private:
  ReferencePoint point_;
};

/// Heading psi of a body attitude q_WB = (w, x, y, z): the yaw of x_B projected onto the ground
/// plane (ZYX Euler yaw), rad in (-pi, pi].
double heading_of_quaternion(double qw, double qx, double qy, double qz);

}  // namespace nmpc
}  // namespace tabv
