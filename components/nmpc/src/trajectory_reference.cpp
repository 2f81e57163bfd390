#include "tabv/nmpc/trajectory_reference.hpp"

#include <stdexcept>
#include <utility>

namespace tabv {
namespace nmpc {

TrajectoryReference::TrajectoryReference(std::shared_ptr<const model::Trajectory> trajectory, double start_time_s)
    : trajectory_(std::move(trajectory)), start_time_s_(start_time_s) {
  if (trajectory_ == nullptr) throw std::invalid_argument("TrajectoryReference: trajectory is null");
}

void TrajectoryReference::Evaluate(double t_s, ReferencePoint* out) const {
  model::TrajectorySample sample;
  trajectory_->evaluate(t_s - start_time_s_, &sample);
  out->x = sample.ref.x;
  out->u = sample.ref.u;
  out->mode = sample.mode;
}

}  // namespace nmpc
}  // namespace tabv
