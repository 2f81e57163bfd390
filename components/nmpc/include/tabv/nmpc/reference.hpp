#pragma once
/// @file
/// What the NMPC tracks: a reference state, input and locomotion mode for any time.

#include "tabv/model/dynamics.hpp"

namespace tabv {
namespace nmpc {

/// One reference sample x_ref, u_ref (u = [T, tau_B]) and the mode of the stage (mu_g of eqs. 32-33).
struct ReferencePoint {
  model::State x = model::State::Zero();
  model::Input u = model::Input::Zero();
  model::Mode mode = model::Mode::kAerial;
};

/// A reference trajectory the controller samples over its horizon. Implementations must be
/// allocation-free in Evaluate (it runs inside the control loop) and may return non-finite values
/// (the controller rejects them and falls back). The quaternion sign is free: the controller aligns
/// it to the current estimate.
class Reference {
 public:
  virtual ~Reference() = default;
  /// Reference at time t_s (same clock as compute()'s t_now_s). Times outside the trajectory should
  /// return its end points (the controller holds the final state).
  virtual void Evaluate(double t_s, ReferencePoint* out) const = 0;
};

}  // namespace nmpc
}  // namespace tabv
