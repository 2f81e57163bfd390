#include "tabv/model/msg_conversions.hpp"

#include <cmath>
#include <stdexcept>

#include "tabv/runtime/message.hpp"

namespace tabv::model {

double yaw_rad_from_msg(const tabv_msgs_Quaternion& q) { return yaw_rad_of_quaternion(q.w, q.x, q.y, q.z); }

Mode mode_from_msg(const tabv_msgs_Mode& mode) {
  const std::int32_t v = enum_bits(mode);
  if (v == tabv_msgs_MODE_TERRESTRIAL) return Mode::kTerrestrial;
  if (v == tabv_msgs_MODE_AERIAL) return Mode::kAerial;
  throw std::invalid_argument("unknown mode value " + std::to_string(v));
}

tabv_msgs_Mode mode_to_msg(Mode mode) {
  return mode == Mode::kTerrestrial ? tabv_msgs_MODE_TERRESTRIAL : tabv_msgs_MODE_AERIAL;
}

Trajectory trajectory_from_msg(const tabv_msgs_Trajectory& msg, const VehicleParams& vehicle,
                               const FlatnessParams& flatness) {
  if (msg.pieces._length == 0 || msg.pieces._buffer == nullptr) {
    throw std::invalid_argument("trajectory " + std::to_string(msg.id) + " has no pieces");
  }
  std::vector<TrajectoryPiece> pieces(msg.pieces._length);
  for (uint32_t i = 0; i < msg.pieces._length; ++i) {
    const tabv_msgs_TrajectoryPiece& in = msg.pieces._buffer[i];
    TrajectoryPiece& out = pieces[i];
    out.duration_s = in.duration_s;
    for (int k = 0; k < 6; ++k) out.coeffs[static_cast<size_t>(k)] = {in.coeffs[k].x, in.coeffs[k].y, in.coeffs[k].z};
    try {
      out.mode = mode_from_msg(in.mode);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("trajectory piece " + std::to_string(i) + ": " + e.what());
    }
    out.direction = in.direction;
  }
  YawPolicy policy;
  const std::int32_t yaw_policy = enum_bits(msg.yaw_policy);
  if (yaw_policy == tabv_msgs_YAW_ALONG_VELOCITY) {
    policy = YawPolicy::kAlongVelocity;
  } else if (yaw_policy == tabv_msgs_YAW_CONSTANT) {
    policy = YawPolicy::kConstant;
  } else {
    throw std::invalid_argument("trajectory: unknown yaw_policy " + std::to_string(yaw_policy));
  }
  return Trajectory(std::move(pieces), policy, msg.yaw_rad, vehicle, flatness);
}

void trajectory_to_msg(const std::vector<TrajectoryPiece>& pieces, YawPolicy yaw_policy, double yaw_rad,
                       tabv_msgs_Trajectory* msg) {
  resize_sequence(msg->pieces, static_cast<uint32_t>(pieces.size()));
  for (size_t i = 0; i < pieces.size(); ++i) {
    tabv_msgs_TrajectoryPiece& out = msg->pieces._buffer[i];
    out.duration_s = pieces[i].duration_s;
    for (int k = 0; k < 6; ++k) {
      const Eigen::Vector3d& c = pieces[i].coeffs[static_cast<size_t>(k)];
      out.coeffs[k] = {c.x(), c.y(), c.z()};
    }
    out.mode = mode_to_msg(pieces[i].mode);
    out.direction = static_cast<int8_t>(pieces[i].direction);
  }
  msg->yaw_policy = yaw_policy == YawPolicy::kConstant ? tabv_msgs_YAW_CONSTANT : tabv_msgs_YAW_ALONG_VELOCITY;
  msg->yaw_rad = yaw_rad;
}

bool state_from_odometry(const tabv_msgs_Odometry& msg, State* x, Mode* mode, std::string* why) {
  State s;
  s << msg.p_W.x, msg.p_W.y, msg.p_W.z, msg.q_WB.w, msg.q_WB.x, msg.q_WB.y, msg.q_WB.z, msg.v_W.x, msg.v_W.y, msg.v_W.z,
      msg.w_B.x, msg.w_B.y, msg.w_B.z;
  if (!s.allFinite()) {
    if (why != nullptr) *why = "odometry has a non-finite value";
    return false;
  }
  const double qn = s.segment<4>(3).norm();
  if (qn < 0.5 || qn > 1.5) {
    if (why != nullptr) *why = "odometry quaternion has norm " + std::to_string(qn);
    return false;
  }
  s.segment<4>(3) /= qn;
  *x = s;
  *mode = enum_bits(msg.mode) == tabv_msgs_MODE_TERRESTRIAL ? Mode::kTerrestrial : Mode::kAerial;
  return true;
}

}  // namespace tabv::model
