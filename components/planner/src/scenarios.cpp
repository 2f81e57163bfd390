#include "tabv/planner/scenarios.hpp"

#include <random>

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

PrimitiveField random_forest_world(unsigned seed, double size_m, double density_per_m2) {
  PrimitiveField f(
      Eigen::AlignedBox3d(Eigen::Vector3d(0.0, -0.5 * size_m, 0.0), Eigen::Vector3d(size_m, 0.5 * size_m, 3.5)));
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(0.0, size_m), uy(-0.5 * size_m, 0.5 * size_m), ur(0.3, 0.6), uh(0.8, 1.25),
      u01(0.0, 1.0);
  const Eigen::Vector2d start(1.0, 0.0), goal(size_m - 1.0, 0.0);
  const int count = static_cast<int>(density_per_m2 * size_m * size_m);
  for (int k = 0; k < count; ++k) {
    CylinderObstacle c;
    c.center_W = Eigen::Vector2d(ux(rng), uy(rng));
    c.radius_m = ur(rng);
    c.z_max_m = u01(rng) < 0.7 ? uh(rng) : 4.0;
    if ((c.center_W - start).norm() < 2.0 + c.radius_m || (c.center_W - goal).norm() < 2.0 + c.radius_m) continue;
    f.add_cylinder(c);
  }
  f.add_box({Eigen::Vector3d(0.5 * size_m - 0.1, -size_m, 0.0), Eigen::Vector3d(0.5 * size_m + 0.1, size_m, 1.0)});
  return f;
}

}  // namespace tabv::planner
