#include "tabv/planner/scenarios.hpp"

namespace tabv::planner {

PrimitiveField fence_world() {
  PrimitiveField f(Eigen::AlignedBox3d(Eigen::Vector3d(-1.0, -4.0, 0.0), Eigen::Vector3d(11.0, 4.0, 3.5)));
  f.add_box({Eigen::Vector3d(4.9, -10.0, 0.0), Eigen::Vector3d(5.1, 10.0, 1.0)});
  return f;
}

PrimitiveField low_wall_world() {
  PrimitiveField f(Eigen::AlignedBox3d(Eigen::Vector3d(-1.0, -5.0, 0.0), Eigen::Vector3d(11.0, 5.0, 3.5)));
  f.add_box({Eigen::Vector3d(4.0, -1.5, 0.0), Eigen::Vector3d(4.3, 1.5, 1.0)});
  return f;
}

PrimitiveField open_world() {
  return PrimitiveField(Eigen::AlignedBox3d(Eigen::Vector3d(-6.0, -6.0, 0.0), Eigen::Vector3d(6.0, 6.0, 3.5)));
}

}  // namespace tabv::planner
