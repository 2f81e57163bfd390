#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Geometry>

#include "tabv/model/msg_conversions.hpp"
#include "tabv/runtime/message.hpp"

namespace tabv::model {
namespace {

std::vector<TrajectoryPiece> two_pieces() {
  std::vector<TrajectoryPiece> pieces(2);
  pieces[0].duration_s = 1.5;
  pieces[0].mode = Mode::kAerial;
  pieces[0].coeffs[0] = {0.0, 0.0, 1.0};
  pieces[0].coeffs[1] = {1.0, 0.5, 0.0};
  pieces[0].coeffs[3] = {0.01, -0.02, 0.0};
  pieces[1].duration_s = 2.0;
  pieces[1].mode = Mode::kAerial;
  pieces[1].direction = -1;
  pieces[1].coeffs[0] = {1.5, 0.75, 1.0};
  pieces[1].coeffs[5] = {1e-3, 2e-3, 0.0};
  return pieces;
}

TEST(MsgConversions, TrajectoryRoundTripKeepsEveryField) {
  Message<tabv_msgs_Trajectory> msg;
  const auto pieces = two_pieces();
  trajectory_to_msg(pieces, YawPolicy::kConstant, 0.3, &*msg);
  ASSERT_EQ(msg->pieces._length, 2u);
  EXPECT_EQ(msg->pieces._buffer[1].direction, -1);
  EXPECT_EQ(msg->yaw_policy, tabv_msgs_YAW_CONSTANT);
  const Trajectory t = trajectory_from_msg(*msg, VehicleParams());
  ASSERT_EQ(t.num_pieces(), 2u);
  EXPECT_DOUBLE_EQ(t.duration_s(), 3.5);
  EXPECT_EQ(t.yaw_policy(), YawPolicy::kConstant);
  EXPECT_DOUBLE_EQ(t.yaw_rad(), 0.3);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(t.pieces()[i].direction, pieces[i].direction);
    EXPECT_EQ(t.pieces()[i].mode, pieces[i].mode);
    for (size_t k = 0; k < 6; ++k) EXPECT_EQ(t.pieces()[i].coeffs[k], pieces[i].coeffs[k]);
  }
}

TEST(MsgConversions, BadTrajectoriesAreRejectedWithTheFault) {
  Message<tabv_msgs_Trajectory> empty;
  try {
    trajectory_from_msg(*empty, VehicleParams());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "trajectory 0 has no pieces");
  }
  Message<tabv_msgs_Trajectory> msg;
  trajectory_to_msg(two_pieces(), YawPolicy::kAlongVelocity, 0.0, &*msg);
  msg->pieces._buffer[1].mode = static_cast<tabv_msgs_Mode>(7);
  try {
    trajectory_from_msg(*msg, VehicleParams());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "trajectory piece 1: unknown mode value 7");
  }
  msg->pieces._buffer[1].mode = tabv_msgs_MODE_AERIAL;
  msg->pieces._buffer[0].coeffs[2].y = std::nan("");
  EXPECT_THROW(trajectory_from_msg(*msg, VehicleParams()), std::invalid_argument);
}

TEST(MsgConversions, OdometryToState) {
  tabv_msgs_Odometry odom{};
  odom.p_W = {1, 2, 3};
  odom.q_WB = {1.2, 0.0, 0.0, 0.0};  // not unit: normalised
  odom.v_W = {4, 5, 6};
  odom.w_B = {7, 8, 9};
  odom.mode = tabv_msgs_MODE_TERRESTRIAL;
  State x;
  Mode mode;
  ASSERT_TRUE(state_from_odometry(odom, &x, &mode));
  EXPECT_EQ(mode, Mode::kTerrestrial);
  State expected;
  expected << 1, 2, 3, 1, 0, 0, 0, 4, 5, 6, 7, 8, 9;
  EXPECT_EQ(x, expected);
  odom.v_W.y = std::nan("");
  std::string why;
  EXPECT_FALSE(state_from_odometry(odom, &x, &mode, &why));
  EXPECT_EQ(why, "odometry has a non-finite value");
  odom.v_W.y = 0;
  odom.q_WB = {0.0, 0.0, 0.0, 0.0};
  EXPECT_FALSE(state_from_odometry(odom, &x, &mode, &why));
}

}  // namespace
}  // namespace tabv::model

namespace tabv::model {
namespace {

// The heading of an attitude built as Rz(psi) Ry(theta) Rx(phi) is psi (independent reference:
// Eigen's angle-axis composition), for headings all around and pitch and roll off zero.
TEST(MsgConversions, YawFromAQuaternionIsTheEulerHeading) {
  for (double psi = -3.1; psi <= 3.1; psi += 0.37) {
    for (double theta : {-0.6, 0.0, 0.4}) {
      const Eigen::Quaterniond q = Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()) *
                                   Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY()) *
                                   Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX());
      const tabv_msgs_Quaternion m{q.w(), q.x(), q.y(), q.z()};
      EXPECT_NEAR(yaw_rad_from_msg(m), psi, 1e-12) << "psi " << psi << " theta " << theta;
    }
  }
}

}  // namespace
}  // namespace tabv::model
