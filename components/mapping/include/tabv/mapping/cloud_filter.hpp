#pragma once
/// @file
/// The point-cloud stage (PCL inside, not in this header): non-finite points out, range crop,
/// transform to the world frame, floor points separated from obstacle points, voxel-grid
/// downsampling of both.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstddef>
#include <memory>
#include <vector>

#include "tabv/mapping/mapping_params.hpp"

namespace tabv::mapping {

/// The output of one cloud, in the world frame W.
struct FilteredCloud {
  Eigen::Vector3d origin_W = Eigen::Vector3d::Zero();  ///< sensor position: every ray starts here
  std::vector<Eigen::Vector3f> hits_W;                 ///< obstacle points (downsampled): rays that end in a hit
  std::vector<Eigen::Vector3f> free_rays_W;            ///< floor points and rays cut at max_range_m (downsampled)
  std::size_t points_in = 0;                           ///< points in the cloud
  std::size_t no_return = 0;                           ///< NaN xyz (the camera's "no return"): no information
  std::size_t invalid = 0;                             ///< Inf, or NaN in only some coordinates: malformed, dropped
  std::size_t too_near = 0;                            ///< nearer than min_range_m
  std::size_t beyond_range = 0;                        ///< farther than max_range_m (kept as free rays)
  std::size_t ground = 0;                              ///< floor points (kept as free rays)
  std::size_t obstacle_points = 0;                     ///< before downsampling
  void clear();
};

class CloudFilter {
 public:
  /// Throws std::invalid_argument if params are invalid.
  explicit CloudFilter(const MappingParams& params);
  ~CloudFilter();
  CloudFilter(const CloudFilter&) = delete;
  CloudFilter& operator=(const CloudFilter&) = delete;

  /// xyz: 3 * n_points floats. in_world_frame: the points are in W already (only the origin is
  /// taken from T_WC), else in the camera frame C and transformed by T_WC.
  void filter(const float* xyz, std::size_t n_points, bool in_world_frame, const Eigen::Isometry3d& T_WC,
              FilteredCloud* out);

 private:
  struct Impl;
  MappingParams params_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tabv::mapping
