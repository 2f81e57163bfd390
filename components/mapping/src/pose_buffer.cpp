#include "tabv/mapping/pose_buffer.hpp"

#include <algorithm>
#include <cmath>

namespace tabv::mapping {

const char* to_string(PoseLookup lookup) {
  switch (lookup) {
    case PoseLookup::kOk:
      return "ok";
    case PoseLookup::kEmpty:
      return "no pose received yet";
    case PoseLookup::kTooOld:
      return "cloud older than every pose kept";
    case PoseLookup::kTooNew:
      return "cloud newer than the newest pose by more than pose_tolerance_s";
    case PoseLookup::kGap:
      return "no pose within pose_tolerance_s of the cloud stamp";
  }
  return "?";
}

const char* to_string(PoseInsert insert) {
  switch (insert) {
    case PoseInsert::kOk:
      return "ok";
    case PoseInsert::kNotFinite:
      return "pose with NaN/Inf or a zero quaternion";
    case PoseInsert::kOutOfOrder:
      return "pose not newer than the newest one";
  }
  return "?";
}

PoseInsert PoseBuffer::add(const StampedPose& pose) {
  const double qn = pose.q_WB.coeffs().norm();
  if (!pose.p_WB.allFinite() || !pose.q_WB.coeffs().allFinite() || !(qn > 1e-9)) return PoseInsert::kNotFinite;
  if (!poses_.empty() && pose.stamp_ns <= poses_.back().stamp_ns) return PoseInsert::kOutOfOrder;
  StampedPose p = pose;
  p.q_WB.coeffs() /= qn;
  poses_.push_back(p);
  while (poses_.size() > 2 && poses_.front().stamp_ns < p.stamp_ns - keep_ns_) poses_.pop_front();
  return PoseInsert::kOk;
}

PoseLookup PoseBuffer::lookup(std::int64_t t_ns, double tolerance_s, StampedPose* out) const {
  if (poses_.empty()) return PoseLookup::kEmpty;
  const auto tol_ns = static_cast<std::int64_t>(tolerance_s * 1e9);
  if (t_ns <= poses_.front().stamp_ns) {
    if (poses_.front().stamp_ns - t_ns > tol_ns) return PoseLookup::kTooOld;
    *out = poses_.front();
    out->stamp_ns = t_ns;
    return PoseLookup::kOk;
  }
  if (t_ns >= poses_.back().stamp_ns) {
    if (t_ns - poses_.back().stamp_ns > tol_ns) return PoseLookup::kTooNew;
    *out = poses_.back();
    out->stamp_ns = t_ns;
    return PoseLookup::kOk;
  }
  // First pose with stamp > t; its predecessor has stamp <= t.
  const auto after = std::upper_bound(poses_.begin(), poses_.end(), t_ns,
                                      [](std::int64_t t, const StampedPose& p) { return t < p.stamp_ns; });
  const StampedPose& b = *after;
  const StampedPose& a = *(after - 1);
  if (t_ns - a.stamp_ns > tol_ns || b.stamp_ns - t_ns > tol_ns) return PoseLookup::kGap;
  const double s = static_cast<double>(t_ns - a.stamp_ns) / static_cast<double>(b.stamp_ns - a.stamp_ns);
  out->stamp_ns = t_ns;
  out->p_WB = (1.0 - s) * a.p_WB + s * b.p_WB;
  out->q_WB = a.q_WB.slerp(s, b.q_WB);  // Eigen's slerp takes the shorter arc
  return PoseLookup::kOk;
}

}  // namespace tabv::mapping
