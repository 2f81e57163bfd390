#pragma once
/// @file
/// Reference adapter: a model::Trajectory (planner pieces with a mode each) sampled through the model
/// library's flatness map (paper Sec. III-B), on the controller's clock.

#include <memory>

#include "tabv/model/trajectory.hpp"
#include "tabv/nmpc/reference.hpp"

namespace tabv {
namespace nmpc {

/// x_ref(t), u_ref(t) and the mode of a trajectory that starts at start_time_s (controller clock).
class TrajectoryReference final : public Reference {
 public:
  /// trajectory must not be null (throws std::invalid_argument).
  TrajectoryReference(std::shared_ptr<const model::Trajectory> trajectory, double start_time_s);

  /// Evaluates the trajectory at t_s - start_time_s (clamped to its ends); allocation-free.
  void Evaluate(double t_s, ReferencePoint* out) const override;

  const model::Trajectory& trajectory() const { return *trajectory_; }
  double start_time_s() const { return start_time_s_; }

 private:
  std::shared_ptr<const model::Trajectory> trajectory_;
  double start_time_s_;
};

}  // namespace nmpc
}  // namespace tabv
