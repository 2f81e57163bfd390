#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "tabv/mapping/mapping_params.hpp"
#include "tabv/sim/sim_params.hpp"

namespace tabv::mapping {
namespace {

struct Spec {
  std::string unit;
  std::optional<double> min, max;
  std::string doc;
};
// The loader's view of visit(): the keys it lists.
struct Lister {
  std::vector<std::string> keys;
  template <class T>
  void operator()(const char* key, T&, const Spec&) {
    keys.emplace_back(key);
  }
};

TEST(MappingParams, DefaultsAreValidAndEveryFieldIsListed) {
  MappingParams p;
  std::string error;
  EXPECT_TRUE(p.IsValid(&error)) << error;
  Lister lister;
  p.visit(lister);
  EXPECT_EQ(lister.keys.size(), 23u);
}

// The graphs leave both at their defaults: the mapper's camera model must be the simulator's
// camera, and a no-return ray no longer than its max depth (the distance it knows to be free).
TEST(MappingParams, CameraDefaultsAreTheSimulatorsDepthCamera) {
  const MappingParams p;
  const sim::DepthCameraParams cam;
  EXPECT_EQ(p.camera_width_px, cam.width_px);
  EXPECT_EQ(p.camera_height_px, cam.height_px);
  EXPECT_EQ(p.camera_horizontal_fov_rad, cam.horizontal_fov_rad);
  EXPECT_EQ(p.camera_vertical_fov_rad, cam.vertical_fov_rad);
  EXPECT_EQ(p.camera_tilt_down_rad, cam.tilt_down_rad);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(p.camera_position_B_m[static_cast<std::size_t>(i)], cam.position_B_m[i]);
  EXPECT_GT(p.no_return_range_m, 0.0);
  EXPECT_LE(p.no_return_range_m, cam.max_depth_m);
  EXPECT_EQ(p.max_range_m, cam.max_depth_m);
}

TEST(MappingParams, ErrorsNameTheField) {
  const auto error_of = [](auto change) {
    MappingParams p;
    change(p);
    std::string e;
    EXPECT_FALSE(p.IsValid(&e));
    return e;
  };
  EXPECT_NE(error_of([](MappingParams& p) { p.max_range_m = -1.0; }).find("max_range_m"), std::string::npos);
  EXPECT_NE(error_of([](MappingParams& p) { p.voxel_size_m = std::nan(""); }).find("voxel_size_m: must be finite"),
            std::string::npos);
  EXPECT_NE(error_of([](MappingParams& p) { p.min_range_m = 9.0; }).find("min_range_m"), std::string::npos);
  EXPECT_NE(error_of([](MappingParams& p) {
              p.camera_position_B_m = {0.1, 0.0};
            }).find("camera_position_B_m"),
            std::string::npos);
  EXPECT_NE(error_of([](MappingParams& p) { p.occupancy_threshold = 0.98; }).find("occupancy_threshold"),
            std::string::npos);
  EXPECT_NE(error_of([](MappingParams& p) { p.prob_miss = 0.6; }).find("prob_miss"), std::string::npos);
  EXPECT_NE(error_of([](MappingParams& p) { p.max_points = 0; }).find("max_points"), std::string::npos);
}

}  // namespace
}  // namespace tabv::mapping
