#pragma once
/// @file
/// The mapping pipeline without middleware: odometry into a PoseBuffer; each depth cloud matched
/// to the pose at its stamp, filtered (CloudFilter) and ray-cast into the OccupancyMap. The
/// component (component.cpp) is a thin adapter over this class; tests and the benchmark call it
/// directly.
///
/// A cloud that cannot be used is dropped whole with a status naming the reason (CloudStatus)
/// and never touches the map: empty, larger than max_points, width * height not matching the
/// points, an unknown frame, no pose within pose_tolerance_s, a stamp not newer than the last
/// inserted cloud, or no usable point left. Inside a usable cloud, each pixel is one of:
///   * a finite point: a hit (or a free ray if it is floor or beyond max_range_m);
///   * +Inf in all three coordinates, the camera's "no return" (nothing within its max depth):
///     the free ray of that pixel, rebuilt from its index with the camera model in the params
///     (tabv::sim::PinholeModel, the DepthCamera's), of min(no_return_range_m, max_range_m) from the
///     camera position at the stamp, with no hit (OctoMap's maxrange). A cloud whose width x height
///     is not camera_width_px x camera_height_px keeps its points, but its +Inf pixels are not used
///     and the report's message says so;
///   * NaN in all three coordinates, "no measurement" (e.g. nearer than the camera's min depth):
///     no information, dropped and counted (it must never clear the obstacle right in front);
///   * anything else (-Inf, Inf or NaN in some coordinates only, Inf mixed with NaN): malformed,
///     dropped and counted, with a message.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstddef>
#include <cstdint>
#include <string>

#include "tabv/mapping/cloud_filter.hpp"
#include "tabv/mapping/mapping_params.hpp"
#include "tabv/mapping/occupancy_map.hpp"
#include "tabv/mapping/pose_buffer.hpp"

namespace tabv::mapping {

enum class CloudStatus {
  kInserted,
  kEmpty,          ///< no points at all
  kOversized,      ///< more than max_points
  kMalformed,      ///< xyz length is not 3 * width * height
  kUnknownFrame,   ///< frame_id is neither "world" nor "camera"
  kNoPose,         ///< no pose within pose_tolerance_s of the stamp
  kOutOfOrder,     ///< stamp not newer than the last inserted cloud
  kNoValidPoints,  ///< no hit and no free ray left (every point NaN, malformed, too near, or unused +Inf)
};
const char* to_string(CloudStatus status);

/// What happened to one cloud.
struct CloudReport {
  CloudStatus status = CloudStatus::kInserted;
  std::string message;  ///< empty when inserted cleanly; else the reason, naming the value at fault
  std::int64_t stamp_ns = 0;
  std::size_t points_in = 0;
  std::size_t points_kept = 0;               ///< hits + free rays after downsampling (0 if dropped)
  std::size_t hits_kept = 0;                 ///< of which hits
  std::size_t free_rays_kept = 0;            ///< of which free rays (floor, cut at max_range_m, no return)
  std::size_t points_invalid = 0;            ///< malformed (-Inf, partial Inf/NaN)
  std::size_t points_no_measurement = 0;     ///< NaN pixels
  std::size_t points_no_return = 0;          ///< +Inf pixels used as free rays
  std::size_t points_no_return_unused = 0;   ///< +Inf pixels not used (camera model mismatch, or off)
  std::size_t points_no_return_skipped = 0;  ///< +Inf pixels off this cloud's no_return_pixel_stride sub-grid
  std::size_t points_ground = 0;
  /// width x height is not camera_width_px x camera_height_px (the message says so when +Inf
  /// pixels were lost to it; a cloud without any, e.g. an unorganised one, is fine as it is).
  bool camera_model_mismatch = false;
  double filter_ms = 0.0;
  InsertSummary insert;
  double total_ms = 0.0;
  bool inserted() const { return status == CloudStatus::kInserted; }
};

class Mapper {
 public:
  /// Throws std::invalid_argument naming the field if params are invalid.
  explicit Mapper(const MappingParams& params);

  PoseInsert add_pose(const StampedPose& pose_WB);

  /// xyz: n_floats floats (x0, y0, z0, x1, ...) of an organised width x height cloud (an
  /// unorganised cloud: height 1). frame_id "world" (points in W) or "camera" (optical frame).
  CloudReport insert_cloud(std::int64_t stamp_ns, const std::string& frame_id, const float* xyz, std::size_t n_floats,
                           std::uint32_t width, std::uint32_t height);

  const OccupancyMap& map() const { return map_; }
  const MappingParams& params() const { return params_; }
  const PoseBuffer& poses() const { return poses_; }
  std::size_t clouds_inserted() const { return clouds_inserted_; }
  std::size_t clouds_dropped() const { return clouds_dropped_; }
  /// Increments with every inserted cloud (the component publishes when it changed).
  std::uint64_t map_version() const { return clouds_inserted_; }

 private:
  CloudReport drop(CloudReport r, CloudStatus status, std::string message);

  MappingParams params_;
  Eigen::Isometry3d T_BC_ = Eigen::Isometry3d::Identity();
  PoseBuffer poses_;
  CloudFilter filter_;
  OccupancyMap map_;
  FilteredCloud filtered_;
  std::int64_t last_cloud_ns_ = -1;
  bool any_cloud_ = false;
  std::size_t clouds_inserted_ = 0;
  std::size_t clouds_dropped_ = 0;
};

}  // namespace tabv::mapping
