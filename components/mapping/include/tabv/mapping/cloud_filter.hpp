#pragma once
/// @file
/// The point-cloud stage (PCL inside, not in this header): no-measurement (NaN) and malformed
/// points out, no-return (+Inf) pixels to free rays, range crop, transform to the world frame,
/// floor points separated from obstacle points, voxel-grid downsampling of both.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "tabv/mapping/mapping_params.hpp"

namespace tabv::mapping {

/// The output of one cloud, in the world frame W.
struct FilteredCloud {
  Eigen::Vector3d origin_W = Eigen::Vector3d::Zero();  ///< sensor position: every ray starts here
  std::vector<Eigen::Vector3f> hits_W;                 ///< obstacle points (downsampled): rays that end in a hit
  /// Rays without a hit (downsampled): floor points, rays cut at max_range_m, and the rays of
  /// no-return pixels.
  std::vector<Eigen::Vector3f> free_rays_W;
  std::size_t points_in = 0;           ///< points in the cloud
  std::size_t no_measurement = 0;      ///< NaN xyz (e.g. nearer than the camera's min depth): no information
  std::size_t no_return = 0;           ///< +Inf xyz used as free rays of no_return_range_m
  std::size_t no_return_unused = 0;    ///< +Inf xyz not used (camera model mismatch, or no_return_range_m 0)
  std::size_t no_return_skipped = 0;   ///< +Inf xyz off this cloud's no_return_pixel_stride sub-grid
  bool camera_model_mismatch = false;  ///< width x height is not camera_width_px x camera_height_px
  std::size_t invalid = 0;             ///< -Inf, Inf or NaN in only some coordinates, Inf mixed with NaN: malformed
  std::size_t too_near = 0;            ///< nearer than min_range_m
  std::size_t beyond_range = 0;        ///< farther than max_range_m (kept as free rays)
  std::size_t ground = 0;              ///< floor points (kept as free rays)
  std::size_t obstacle_points = 0;     ///< before downsampling
  void clear();
};

class CloudFilter {
 public:
  /// Throws std::invalid_argument if params are invalid.
  explicit CloudFilter(const MappingParams& params);
  ~CloudFilter();
  CloudFilter(const CloudFilter&) = delete;
  CloudFilter& operator=(const CloudFilter&) = delete;

  /// xyz: 3 * n_points floats of an organised width x height cloud (width * height == n_points).
  /// in_world_frame: the points are in W already (only the origin is taken from T_WC), else in the
  /// camera frame C and transformed by T_WC. A +Inf pixel becomes the free ray of its pixel
  /// (sim::PinholeModel of the params' camera, rotated by T_WC) if width x height is the params'
  /// image size and no_return_range_m > 0, on this cloud's no_return_pixel_stride sub-grid.
  void filter(const float* xyz, std::size_t n_points, std::uint32_t width, std::uint32_t height, bool in_world_frame,
              const Eigen::Isometry3d& T_WC, FilteredCloud* out);

 private:
  struct Impl;
  MappingParams params_;
  std::vector<Eigen::Vector3f> rays_C_;  // per pixel of the params' camera, unit
  std::uint64_t clouds_ = 0;             // clouds filtered: the no-return sub-grid's phase
  std::unique_ptr<Impl> impl_;
};

}  // namespace tabv::mapping
