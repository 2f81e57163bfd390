#include <gtest/gtest.h>

#include <cmath>

#include "tabv/mapping/pose_buffer.hpp"

namespace tabv::mapping {
namespace {

StampedPose pose(std::int64_t t_ns, const Eigen::Vector3d& p, double yaw) {
  StampedPose s;
  s.stamp_ns = t_ns;
  s.p_WB = p;
  s.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  return s;
}

TEST(PoseBuffer, InterpolatesPositionLinearlyAndAttitudeBySlerp) {
  PoseBuffer b;
  ASSERT_EQ(b.add(pose(1'000'000'000, {0, 0, 0}, 0.0)), PoseInsert::kOk);
  ASSERT_EQ(b.add(pose(1'010'000'000, {1, 2, -1}, M_PI / 2)), PoseInsert::kOk);
  StampedPose out;
  ASSERT_EQ(b.lookup(1'002'500'000, 0.05, &out), PoseLookup::kOk);
  EXPECT_NEAR((out.p_WB - Eigen::Vector3d(0.25, 0.5, -0.25)).norm(), 0.0, 1e-12);
  // SLERP about a fixed axis: the angle is interpolated linearly (an independent closed form).
  const Eigen::AngleAxisd aa(out.q_WB);
  EXPECT_NEAR(aa.angle() * aa.axis().z(), 0.25 * M_PI / 2, 1e-12);
  EXPECT_NEAR(out.q_WB.norm(), 1.0, 1e-12);
  EXPECT_EQ(out.stamp_ns, 1'002'500'000);
}

TEST(PoseBuffer, ToleranceAndEnds) {
  PoseBuffer b;
  StampedPose out;
  EXPECT_EQ(b.lookup(0, 0.05, &out), PoseLookup::kEmpty);
  b.add(pose(1'000'000'000, {0, 0, 0}, 0.0));
  b.add(pose(1'200'000'000, {1, 0, 0}, 0.0));  // a 0.2 s hole in the odometry
  EXPECT_EQ(b.lookup(1'100'000'000, 0.05, &out), PoseLookup::kGap);
  EXPECT_EQ(b.lookup(1'100'000'000, 0.15, &out), PoseLookup::kOk);
  EXPECT_EQ(b.lookup(1'240'000'000, 0.05, &out), PoseLookup::kOk);  // newest held within tolerance
  EXPECT_DOUBLE_EQ(out.p_WB.x(), 1.0);
  EXPECT_EQ(b.lookup(1'260'000'000, 0.05, &out), PoseLookup::kTooNew);
  EXPECT_EQ(b.lookup(900'000'000, 0.05, &out), PoseLookup::kTooOld);
  EXPECT_EQ(b.lookup(960'000'000, 0.05, &out), PoseLookup::kOk);
}

TEST(PoseBuffer, RejectsBadAndOutOfOrderPosesAndForgetsOldOnes) {
  PoseBuffer b(1.0);
  EXPECT_EQ(b.add(pose(1'000'000'000, {NAN, 0, 0}, 0.0)), PoseInsert::kNotFinite);
  StampedPose zero_q = pose(1'000'000'000, {0, 0, 0}, 0.0);
  zero_q.q_WB.coeffs().setZero();
  EXPECT_EQ(b.add(zero_q), PoseInsert::kNotFinite);
  EXPECT_EQ(b.add(pose(1'000'000'000, {0, 0, 0}, 0.0)), PoseInsert::kOk);
  EXPECT_EQ(b.add(pose(1'000'000'000, {0, 0, 0}, 0.0)), PoseInsert::kOutOfOrder);
  EXPECT_EQ(b.add(pose(900'000'000, {0, 0, 0}, 0.0)), PoseInsert::kOutOfOrder);
  for (int i = 1; i <= 300; ++i) b.add(pose(1'000'000'000 + i * 10'000'000LL, {0, 0, 0}, 0.0));
  EXPECT_LE(b.size(), 102u);  // 1 s of 100 Hz poses kept
  StampedPose out;
  EXPECT_EQ(b.lookup(1'000'000'000, 0.05, &out), PoseLookup::kTooOld);
  EXPECT_STRNE(to_string(PoseLookup::kGap), "?");
}

}  // namespace
}  // namespace tabv::mapping
