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
/// inserted cloud, or no usable point left. Inside a usable cloud, NaN points (no return) and
/// malformed points (Inf, partial NaN) are filtered out and counted.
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
  kNoValidPoints,  ///< every point NaN/Inf or too near
};
const char* to_string(CloudStatus status);

/// What happened to one cloud.
struct CloudReport {
  CloudStatus status = CloudStatus::kInserted;
  std::string message;  ///< empty when inserted cleanly; else the reason, naming the value at fault
  std::int64_t stamp_ns = 0;
  std::size_t points_in = 0;
  std::size_t points_kept = 0;  ///< hits + free rays after downsampling (0 if dropped)
  std::size_t points_invalid = 0;
  std::size_t points_no_return = 0;
  std::size_t points_ground = 0;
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
