#pragma once
/// @file
/// Hold reference: stand still where the vehicle is. On the ground the wheels stay put with the body
/// level (pitch 0, thrust T_c of Sec. III-B); in the air the vehicle hovers. What the NMPC tracks
/// before the first trajectory arrives: with no reference the controller's safe command idles the
/// rotors on the ground, and a vehicle whose centre of mass is off the axle (every real one) then
/// tips over on its two passive wheels.

#include <memory>

#include "tabv/model/flatness.hpp"
#include "tabv/model/trajectory.hpp"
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

/// A stop from the estimate's motion: one trajectory piece (quartic: c5 = 0) p(u) = p0 + v0 T (u - u^3 +
/// u^4 / 2), u = tau / T, so v = v0 (1 - 3u^2 + 2u^3) goes from v0 to 0 and a is 0 at both ends with its
/// peak 1.5 |v0| / T at u = 1/2 (the jerk jumps to -6 v0 / T^2 at the start); T = max(1.5 |v0| /
/// max_decel_mps2, min_duration_s). In the estimate's mode: on the ground along the heading (the
/// velocity's component along it; eta -1 when it points behind), at the contact height; in the air in
/// 3-D, with the heading held (YawPolicy::kConstant at the estimate's heading), and a sinking stop
/// shortened so that it ends no lower than 5 cm above the contact height. A straight stop, not one
/// along the path the planner checked: at most 0.75 |v0|^2 / max_decel_mps2 long. What
/// the NMPC tracks when the trajectory's publisher goes away: a step to a HoldReference at speed
/// pitched the braking vehicle onto its rotors. Throws std::invalid_argument on an unusable
/// estimate or a non-positive deceleration.
std::shared_ptr<const model::Trajectory> stop_trajectory(const StateEstimate& estimate,
                                                         const model::VehicleParams& vehicle,
                                                         const model::FlatnessParams& flatness, double max_decel_mps2,
                                                         double min_duration_s = 0.2);

}  // namespace nmpc
}  // namespace tabv
