// World files: tabv::sim::parse_world_yaml (tabv::Error), then build_world, which runs the forest
// generator and builds the obstacle index (std::runtime_error naming the file), then the queries the
// simulator's sensors and the ground-truth ESDF make.
#include <stdexcept>
#include <string>
#include <vector>

#include "fuzz_input.hpp"
#include "tabv/config/error.hpp"
#include "tabv/sim/world_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  tabv::sim::WorldFile file;
  try {
    file = tabv::sim::parse_world_yaml(tabv::fuzz::text_of(data, size), "fuzz.yaml");
  } catch (const tabv::Error&) {
    return 0;
  }
  try {
    const tabv::sim::World world = tabv::sim::build_world(file);
    const tabv::sim::WorldInfo& info = world.info();
    const Eigen::Vector2d mid = 0.5 * (info.bounds.min_xy_m + info.bounds.max_xy_m);
    const Eigen::Vector3d p(mid.x(), mid.y(), 0.5 * info.ceiling_m);
    Eigen::Vector3d gradient;
    (void)world.signed_distance(p, &gradient);
    (void)world.is_occupied(p, 0.1);
    (void)world.cast_ray(p, Eigen::Vector3d(1.0, 0.0, 0.0), 10.0);
    std::vector<int> near;
    world.obstacles_near(mid, 1.0, &near);
  } catch (const std::runtime_error&) {
  }
  return 0;
}
