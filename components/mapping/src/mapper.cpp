#include "tabv/mapping/mapper.hpp"

#include <chrono>
#include <stdexcept>
#include <string>

#include "tabv/sim/pinhole.hpp"

namespace tabv::mapping {

const char* to_string(CloudStatus status) {
  switch (status) {
    case CloudStatus::kInserted:
      return "inserted";
    case CloudStatus::kEmpty:
      return "empty cloud";
    case CloudStatus::kOversized:
      return "oversized cloud";
    case CloudStatus::kMalformed:
      return "malformed cloud";
    case CloudStatus::kUnknownFrame:
      return "unknown frame";
    case CloudStatus::kNoPose:
      return "no pose";
    case CloudStatus::kOutOfOrder:
      return "out-of-order stamp";
    case CloudStatus::kNoValidPoints:
      return "no valid points";
  }
  return "?";
}

namespace {
const MappingParams& checked(const MappingParams& p) {
  std::string error;
  if (!p.IsValid(&error)) throw std::invalid_argument("mapping params: " + error);
  return p;
}
}  // namespace

Mapper::Mapper(const MappingParams& params)
    : params_(checked(params)), poses_(params.pose_buffer_s), filter_(params), map_(OccupancyMapOptions::from(params)) {
  T_BC_.linear() = sim::optical_rotation_BC(params.camera_tilt_down_rad);
  T_BC_.translation() =
      Eigen::Vector3d(params.camera_position_B_m[0], params.camera_position_B_m[1], params.camera_position_B_m[2]);
}

PoseInsert Mapper::add_pose(const StampedPose& pose_WB) { return poses_.add(pose_WB); }

CloudReport Mapper::drop(CloudReport r, CloudStatus status, std::string message) {
  r.status = status;
  r.message = std::move(message);
  r.points_kept = 0;
  ++clouds_dropped_;
  return r;
}

CloudReport Mapper::insert_cloud(std::int64_t stamp_ns, const std::string& frame_id, const float* xyz,
                                 std::size_t n_floats, std::uint32_t width, std::uint32_t height) {
  const auto t0 = std::chrono::steady_clock::now();
  CloudReport r;
  r.stamp_ns = stamp_ns;
  const std::size_t n_points = n_floats / 3;
  r.points_in = n_points;
  const std::string at = "cloud at t = " + std::to_string(static_cast<double>(stamp_ns) * 1e-9) + " s: ";
  if (n_floats == 0 || xyz == nullptr) return drop(r, CloudStatus::kEmpty, at + "no points");
  if (n_points > static_cast<std::size_t>(params_.max_points)) {
    return drop(r, CloudStatus::kOversized,
                at + std::to_string(n_points) + " points > max_points " + std::to_string(params_.max_points));
  }
  if (n_floats % 3 != 0 || static_cast<std::size_t>(width) * height != n_points) {
    return drop(r, CloudStatus::kMalformed,
                at + std::to_string(n_floats) + " floats do not make width x height = " + std::to_string(width) +
                    " x " + std::to_string(height) + " xyz points");
  }
  bool in_world = false;
  if (frame_id == "world") {
    in_world = true;
  } else if (frame_id != "camera") {
    return drop(r, CloudStatus::kUnknownFrame, at + "frame_id '" + frame_id + "' is neither 'world' nor 'camera'");
  }
  if (any_cloud_ && stamp_ns <= last_cloud_ns_) {
    return drop(r, CloudStatus::kOutOfOrder,
                at + "not newer than the last inserted cloud (t = " +
                    std::to_string(static_cast<double>(last_cloud_ns_) * 1e-9) + " s)");
  }
  StampedPose pose;
  const PoseLookup lookup = poses_.lookup(stamp_ns, params_.pose_tolerance_s, &pose);
  if (lookup != PoseLookup::kOk) return drop(r, CloudStatus::kNoPose, at + to_string(lookup));

  Eigen::Isometry3d T_WB = Eigen::Isometry3d::Identity();
  T_WB.linear() = pose.q_WB.toRotationMatrix();
  T_WB.translation() = pose.p_WB;
  const Eigen::Isometry3d T_WC = T_WB * T_BC_;
  const auto t1 = std::chrono::steady_clock::now();
  filter_.filter(xyz, n_points, width, height, in_world, T_WC, &filtered_);
  const auto t2 = std::chrono::steady_clock::now();
  r.filter_ms = std::chrono::duration<double, std::milli>(t2 - t1).count();
  r.points_invalid = filtered_.invalid;
  r.points_no_measurement = filtered_.no_measurement;
  r.points_no_return = filtered_.no_return;
  r.points_no_return_unused = filtered_.no_return_unused;
  r.points_no_return_skipped = filtered_.no_return_skipped;
  r.points_ground = filtered_.ground;
  r.camera_model_mismatch = filtered_.camera_model_mismatch;
  // The no-return pixels of a cloud that is not the configured camera's image: their rays are
  // unknown, so they are not used (the cloud's points are).
  std::string mismatch;
  if (filtered_.camera_model_mismatch && filtered_.no_return_unused > 0) {
    mismatch = std::to_string(filtered_.no_return_unused) + " no-return (+Inf) pixels not used: the cloud is " +
               std::to_string(width) + " x " + std::to_string(height) +
               ", the camera (camera_width_px x camera_height_px) " + std::to_string(params_.camera_width_px) + " x " +
               std::to_string(params_.camera_height_px);
  }
  if (filtered_.hits_W.empty() && filtered_.free_rays_W.empty()) {
    return drop(r, CloudStatus::kNoValidPoints,
                at + "no usable point (" + std::to_string(filtered_.no_measurement) + " no measurement (NaN), " +
                    std::to_string(filtered_.no_return_unused) + " no return (+Inf) not used, " +
                    std::to_string(filtered_.invalid) + " malformed (-Inf, partial Inf/NaN), " +
                    std::to_string(filtered_.too_near) + " nearer than min_range_m)" +
                    (mismatch.empty() ? "" : "; " + mismatch));
  }
  r.insert = map_.insert(filtered_.origin_W, filtered_.hits_W, filtered_.free_rays_W);
  r.points_kept = filtered_.hits_W.size() + filtered_.free_rays_W.size();
  r.hits_kept = filtered_.hits_W.size();
  r.free_rays_kept = filtered_.free_rays_W.size();
  if (filtered_.invalid > 0) {
    r.message = at + std::to_string(filtered_.invalid) + " malformed points (-Inf, partial Inf/NaN) filtered out";
  }
  if (!mismatch.empty()) r.message += (r.message.empty() ? at : "; ") + mismatch;
  last_cloud_ns_ = stamp_ns;
  any_cloud_ = true;
  ++clouds_inserted_;
  r.total_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace tabv::mapping
