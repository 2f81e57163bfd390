#pragma once
/// Conversions between the model library's types and the IDL messages, for component adapters
/// (component.cpp files). The model library itself has no DDS code; this small library is the
/// bridge, so that every component converts a trajectory or an odometry message the same way.
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "tabv/model/dynamics.hpp"
#include "tabv/model/trajectory.hpp"
#include "tabv/msgs.hpp"

namespace tabv::model {

/// Builds a model::Trajectory from a trajectory message. Throws std::invalid_argument naming the
/// piece and field at fault (no pieces, bad duration, non-finite coefficient, direction not +-1,
/// unknown mode or yaw policy).
Trajectory trajectory_from_msg(const tabv_msgs_Trajectory& msg, const VehicleParams& vehicle,
                               const FlatnessParams& flatness = FlatnessParams());

/// Fills a trajectory message (sequence memory owned by the message; see tabv::Message).
void trajectory_to_msg(const std::vector<TrajectoryPiece>& pieces, YawPolicy yaw_policy, double yaw_rad,
                       tabv_msgs_Trajectory* msg);

/// State x = [p, q, v, w] from an odometry message; false (and *why) if a value is not finite or
/// the quaternion is degenerate. The quaternion is normalised.
bool state_from_odometry(const tabv_msgs_Odometry& msg, State* x, Mode* mode, std::string* why = nullptr);

/// An IDL enum field's value as its 32-bit integer, read without loading the enum: a sample built
/// by another program may hold any value there, and loading a value that is no enumerator is
/// undefined behaviour in C++ (UBSan reports it). Compare the result with the enumerators.
template <class Enum>
std::int32_t enum_bits(const Enum& field) {
  static_assert(sizeof(Enum) == sizeof(std::int32_t), "IDL enums are 32-bit");
  std::int32_t value;
  std::memcpy(&value, &field, sizeof value);
  return value;
}

/// Throws std::invalid_argument for a value that is no mode.
Mode mode_from_msg(const tabv_msgs_Mode& mode);
/// Heading psi of an attitude message (the yaw of a z-y-x Euler decomposition), rad, in (-pi, pi].
double yaw_rad_from_msg(const tabv_msgs_Quaternion& q_WB);
tabv_msgs_Mode mode_to_msg(Mode mode);

}  // namespace tabv::model
