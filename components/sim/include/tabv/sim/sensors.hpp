#pragma once
/// Sensor models of the simulator. They turn true quantities into measurements and own their
/// random streams; the Simulator schedules them. All are allocation-free per sample.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <vector>

#include "tabv/sim/pinhole.hpp"
#include "tabv/sim/random.hpp"
#include "tabv/sim/sim_params.hpp"
#include "tabv/sim/world.hpp"

namespace tabv::sim {

/// One IMU sample.
struct ImuSample {
  std::int64_t stamp_ns = 0;
  Eigen::Vector3d gyro_B = Eigen::Vector3d::Zero();   ///< angular rate, rad/s
  Eigen::Vector3d accel_B = Eigen::Vector3d::Zero();  ///< specific force, m/s^2
};

/// Discrete IMU noise of a continuous model sampled every dt (RotorS gazebo_imu_plugin form):
/// measurement = truth + bias + (density / sqrt(dt)) n, bias_{k+1} = bias_k + random_walk sqrt(dt) n,
/// bias_0 ~ N(0, turn_on_sigma^2) per axis.
class ImuNoiseModel {
 public:
  ImuNoiseModel(const ImuParams& params, double sample_period_s, std::uint64_t seed);

  /// Writes the noisy sample for the true rate and specific force (both in the IMU = body axes).
  void sample(const Eigen::Vector3d& true_gyro_B, const Eigen::Vector3d& true_accel_B, std::int64_t stamp_ns,
              ImuSample* out);

  const Eigen::Vector3d& gyro_bias() const { return gyro_bias_; }
  const Eigen::Vector3d& accel_bias() const { return accel_bias_; }

 private:
  double gyro_sigma_d_;
  double gyro_walk_d_;
  double accel_sigma_d_;
  double accel_walk_d_;
  Eigen::Vector3d gyro_bias_;
  Eigen::Vector3d accel_bias_;
  Rng rng_;
};

/// A depth frame as an organised point cloud (width x height, row-major from the top-left pixel:
/// index v * width + u). Each pixel holds one of
///   * a point (finite xyz): the measured return;
///   * +Inf in all three coordinates: no return, nothing within max_depth_m along the pixel's ray
///     (open sky, a far wall); the ray is free that far, and the mapping rebuilds it from the
///     pixel index with the same PinholeModel (pinhole.hpp);
///   * NaN in all three coordinates: no measurement, something nearer than min_depth_m (or,
///     with depth noise, a return pushed beyond max_depth_m); it says nothing about free space.
struct DepthFrame {
  std::int64_t stamp_ns = 0;
  int width = 0;
  int height = 0;
  bool world_frame = true;                                   ///< xyz in W, else in the camera optical frame C
  Eigen::Vector3d p_WC = Eigen::Vector3d::Zero();            ///< camera position in W
  Eigen::Quaterniond q_WC = Eigen::Quaterniond::Identity();  ///< optical frame C in W
  std::vector<float> xyz;                                    ///< 3 * width * height floats, m
  int valid_points = 0;                                      ///< finite points
  int no_return_points = 0;                                  ///< +Inf pixels
};

/// Pinhole depth camera by ray casting against a World. The optical frame C has z along the
/// viewing direction, x to the right of the image and y down.
class DepthCamera {
 public:
  DepthCamera(const DepthCameraParams& params, std::uint64_t seed);

  /// Rotation from the optical frame C to the body frame B (includes the mount tilt).
  const Eigen::Matrix3d& R_BC() const { return R_BC_; }
  /// The pixel -> ray model (pinhole.hpp).
  const PinholeModel& pinhole() const { return pinhole_; }

  /// Renders the frame for a body pose into *frame (whose buffer is reused).
  void render(const World& world, const Eigen::Vector3d& p_WB, const Eigen::Quaterniond& q_WB, std::int64_t stamp_ns,
              DepthFrame* frame);

  /// Allocates frame->xyz for this camera (render() does it too if needed).
  void prepare(DepthFrame* frame) const;

 private:
  DepthCameraParams params_;
  Eigen::Matrix3d R_BC_;
  PinholeModel pinhole_;
  // Per pixel: unit ray direction in C and the ray length per metre of depth (1 / cos).
  std::vector<Eigen::Vector3d> rays_C_;
  std::vector<double> range_per_depth_;
  Rng rng_;
};

}  // namespace tabv::sim
