#pragma once
/// @file
/// A time-ordered buffer of body poses (odometry) that answers "where was the body at time t":
/// linear interpolation of the position and SLERP of the attitude between the two poses around t.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <deque>

namespace tabv::mapping {

/// A body pose in the world frame W at a time.
struct StampedPose {
  std::int64_t stamp_ns = 0;
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
};

enum class PoseLookup {
  kOk,
  kEmpty,   ///< no pose yet
  kTooOld,  ///< t is before the oldest pose kept by more than the tolerance
  kTooNew,  ///< t is after the newest pose by more than the tolerance
  kGap,     ///< the poses around t are farther than the tolerance from it
};
const char* to_string(PoseLookup lookup);

enum class PoseInsert {
  kOk,
  kNotFinite,   ///< NaN/Inf in the position or the quaternion, or a zero quaternion
  kOutOfOrder,  ///< not newer than the newest pose
};
const char* to_string(PoseInsert insert);

class PoseBuffer {
 public:
  /// keep_s: poses older than the newest minus keep_s are forgotten.
  explicit PoseBuffer(double keep_s = 2.0) : keep_ns_(static_cast<std::int64_t>(keep_s * 1e9)) {}

  /// Adds a pose (the quaternion is normalised). Rejects non-finite and out-of-order poses.
  PoseInsert add(const StampedPose& pose);

  /// The pose at t_ns. Inside the buffer: interpolated between the poses just before and just
  /// after t, each of which must lie within tolerance_s of t. Outside: the end pose held, if it
  /// lies within tolerance_s of t (no extrapolation).
  PoseLookup lookup(std::int64_t t_ns, double tolerance_s, StampedPose* out) const;

  std::size_t size() const { return poses_.size(); }
  void clear() { poses_.clear(); }

 private:
  std::int64_t keep_ns_;
  std::deque<StampedPose> poses_;
};

}  // namespace tabv::mapping
