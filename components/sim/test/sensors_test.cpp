// Sensor models against their definitions: IMU white noise, bias random walk and turn-on bias
// statistics; the depth camera's geometry against closed-form pinhole projections, and its
// no-return (+Inf) and no-measurement (NaN) pixels.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tabv/sim/sensors.hpp"

namespace tabv::sim {
namespace {

struct Stats {
  double mean = 0.0;
  double sd = 0.0;
};

Stats stats(const std::vector<double>& x) {
  Stats s;
  for (double v : x) s.mean += v;
  s.mean /= static_cast<double>(x.size());
  for (double v : x) s.sd += (v - s.mean) * (v - s.mean);
  s.sd = std::sqrt(s.sd / static_cast<double>(x.size() - 1));
  return s;
}

ImuParams white_only() {
  ImuParams p;
  p.gyro_bias_random_walk_radps2_per_sqrt_hz = 0.0;
  p.accel_bias_random_walk_mps3_per_sqrt_hz = 0.0;
  p.gyro_turn_on_bias_sigma_radps = 0.0;
  p.accel_turn_on_bias_sigma_mps2 = 0.0;
  return p;
}

TEST(ImuNoise, WhiteNoiseHasTheDiscreteDensity) {
  const ImuParams p = white_only();
  const double dt = 0.001;
  ImuNoiseModel imu(p, dt, 7);
  const Eigen::Vector3d w(0.1, -0.2, 0.3);
  const Eigen::Vector3d a(0.0, 0.0, 9.81);
  std::vector<double> gx, az;
  ImuSample s;
  for (int k = 0; k < 100000; ++k) {
    imu.sample(w, a, k, &s);
    gx.push_back(s.gyro_B.x() - w.x());
    az.push_back(s.accel_B.z() - a.z());
  }
  const Stats g = stats(gx);
  const Stats acc = stats(az);
  const double g_sigma = p.gyro_noise_density_radps_per_sqrt_hz / std::sqrt(dt);
  const double a_sigma = p.accel_noise_density_mps2_per_sqrt_hz / std::sqrt(dt);
  EXPECT_NEAR(g.sd, g_sigma, 0.02 * g_sigma);
  EXPECT_NEAR(acc.sd, a_sigma, 0.02 * a_sigma);
  EXPECT_NEAR(g.mean, 0.0, 4.0 * g_sigma / std::sqrt(1e5));
  EXPECT_NEAR(acc.mean, 0.0, 4.0 * a_sigma / std::sqrt(1e5));
}

TEST(ImuNoise, BiasRandomWalkGrowsWithSqrtTime) {
  ImuParams p;
  p.gyro_noise_density_radps_per_sqrt_hz = 0.0;
  p.accel_noise_density_mps2_per_sqrt_hz = 0.0;
  p.gyro_turn_on_bias_sigma_radps = 0.0;
  p.accel_turn_on_bias_sigma_mps2 = 0.0;
  const double dt = 0.001;
  const int steps = 1000;
  std::vector<double> final_gyro_bias;
  std::vector<double> final_accel_bias;
  ImuSample s;
  for (std::uint64_t chain = 0; chain < 500; ++chain) {
    ImuNoiseModel imu(p, dt, chain);
    for (int k = 0; k < steps; ++k) imu.sample(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), k, &s);
    for (int i = 0; i < 3; ++i) {
      final_gyro_bias.push_back(imu.gyro_bias()[i]);
      final_accel_bias.push_back(imu.accel_bias()[i]);
    }
  }
  const double T = steps * dt;
  const double g_expected = p.gyro_bias_random_walk_radps2_per_sqrt_hz * std::sqrt(T);
  const double a_expected = p.accel_bias_random_walk_mps3_per_sqrt_hz * std::sqrt(T);
  // 1500 samples: the sample standard deviation is within ~2 % (1 sigma); allow 8 %.
  EXPECT_NEAR(stats(final_gyro_bias).sd, g_expected, 0.08 * g_expected);
  EXPECT_NEAR(stats(final_accel_bias).sd, a_expected, 0.08 * a_expected);
}

TEST(ImuNoise, TurnOnBiasHasItsSigmaAndStaysConstantWithoutWalk) {
  ImuParams p = white_only();
  p.gyro_noise_density_radps_per_sqrt_hz = 0.0;
  p.accel_noise_density_mps2_per_sqrt_hz = 0.0;
  p.gyro_turn_on_bias_sigma_radps = 8.7e-3;
  p.accel_turn_on_bias_sigma_mps2 = 0.196;
  std::vector<double> gb, ab;
  for (std::uint64_t seed = 0; seed < 2000; ++seed) {
    ImuNoiseModel imu(p, 0.001, seed);
    ImuSample s;
    imu.sample(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0, &s);
    EXPECT_EQ(s.gyro_B, imu.gyro_bias());
    for (int i = 0; i < 3; ++i) {
      gb.push_back(imu.gyro_bias()[i]);
      ab.push_back(imu.accel_bias()[i]);
    }
  }
  EXPECT_NEAR(stats(gb).sd, 8.7e-3, 0.04 * 8.7e-3);
  EXPECT_NEAR(stats(ab).sd, 0.196, 0.04 * 0.196);
}

DepthCameraParams level_camera() {
  DepthCameraParams p;
  p.position_B_m = Eigen::Vector3d::Zero();
  return p;
}

bool all_inf(const float* q) {
  const float inf = std::numeric_limits<float>::infinity();
  return q[0] == inf && q[1] == inf && q[2] == inf;
}
bool all_nan(const float* q) { return std::isnan(q[0]) && std::isnan(q[1]) && std::isnan(q[2]); }

TEST(DepthCamera, GroundPixelsMatchPinholeProjection) {
  const DepthCameraParams p = level_camera();
  DepthCamera cam(p, 1);
  DepthFrame f;
  const double h = 0.5;
  cam.render(World(), Eigen::Vector3d(1.0, 2.0, h), Eigen::Quaterniond::Identity(), 123, &f);
  ASSERT_EQ(f.width, 160);
  ASSERT_EQ(f.height, 120);
  EXPECT_EQ(f.stamp_ns, 123);
  const double fx = 0.5 * p.width_px / std::tan(0.5 * p.horizontal_fov_rad);
  const double fy = 0.5 * p.height_px / std::tan(0.5 * p.vertical_fov_rad);
  int valid = 0;
  for (int v = 0; v < f.height; ++v) {
    for (int u = 0; u < f.width; ++u) {
      const float* q = &f.xyz[3 * static_cast<std::size_t>(v * f.width + u)];
      const double xn = (u + 0.5 - 0.5 * p.width_px) / fx;   // right
      const double yn = (v + 0.5 - 0.5 * p.height_px) / fy;  // down
      // A level camera looking along +x_W sees the ground at depth h / yn for rows below the centre.
      const bool expect_hit = yn > 0.0 && h / yn <= p.max_depth_m && h / yn >= p.min_depth_m;
      ASSERT_EQ(std::isfinite(q[0]), expect_hit) << "pixel " << u << ", " << v;
      // The rest look at the sky or at ground beyond max_depth_m (none is nearer than min_depth_m).
      if (!expect_hit) {
        ASSERT_TRUE(all_inf(q)) << "pixel " << u << ", " << v;
        continue;
      }
      ++valid;
      const double depth = h / yn;
      EXPECT_NEAR(q[0], 1.0 + depth, 1e-4);       // forward = +x_W
      EXPECT_NEAR(q[1], 2.0 - xn * depth, 1e-4);  // image right = -y_W
      EXPECT_NEAR(q[2], 0.0, 1e-5);
    }
  }
  EXPECT_EQ(valid, f.valid_points);
  EXPECT_EQ(160 * 120 - valid, f.no_return_points);
  EXPECT_GT(valid, 3000);
}

TEST(DepthCamera, WallAndFieldOfView) {
  DepthCameraParams p = level_camera();
  p.see_ground = false;
  DepthCamera cam(p, 1);
  WorldInfo info;
  const World wall(info, {Obstacle::box({4.0, 0.0}, {0.2, 40.0}, 10.0)});  // face at x = 3.9
  DepthFrame f;
  cam.render(wall, Eigen::Vector3d(0.0, 0.0, 3.0), Eigen::Quaterniond::Identity(), 0, &f);
  // Every pixel sees the wall (the 58 deg vertical FOV spans z = 3 -+ 3.9 tan(29 deg) = 0.8 .. 5.2
  // on the face, inside its 0 .. 10 m): all depths are 3.9.
  ASSERT_EQ(f.valid_points, 160 * 120);
  double y_max = 0.0;
  for (int k = 0; k < 160 * 120; ++k) {
    EXPECT_NEAR(f.xyz[3 * static_cast<std::size_t>(k)], 3.9, 1e-5);
    y_max = std::max(y_max, static_cast<double>(f.xyz[3 * static_cast<std::size_t>(k) + 1]));
  }
  // The outermost pixel centres are half a pixel inside the 87 deg horizontal FOV.
  const double fx = 80.0 / std::tan(0.5 * p.horizontal_fov_rad);
  EXPECT_NEAR(y_max, 3.9 * 79.5 / fx, 1e-4);
  EXPECT_NEAR(std::atan(79.5 / fx) * 2.0, p.horizontal_fov_rad, 2.0 * std::atan(1.0 / fx));

  // Beyond max depth: no return.
  cam.render(wall, Eigen::Vector3d(-5.0, 0.0, 3.0), Eigen::Quaterniond::Identity(), 0, &f);
  EXPECT_EQ(f.valid_points, 0);
  EXPECT_EQ(f.no_return_points, 160 * 120);
  // Turned around, the camera looks along -x_W, away from the wall.
  cam.render(wall, Eigen::Vector3d(0.0, 0.0, 3.0),
             Eigen::Quaterniond(Eigen::AngleAxisd(3.141592653589793, Eigen::Vector3d::UnitZ())), 0, &f);
  EXPECT_EQ(f.valid_points, 0);
  // Turned by 90 deg (looking along +y_W, image right = +x_W), a pixel sees the wall if its ray
  // reaches x = 3.9 within the depth limit (depth 3.9 / xn) between the wall's base and top.
  cam.render(wall, Eigen::Vector3d(0.0, 0.0, 3.0),
             Eigen::Quaterniond(Eigen::AngleAxisd(1.5707963267948966, Eigen::Vector3d::UnitZ())), 0, &f);
  const double fy = 60.0 / std::tan(0.5 * p.vertical_fov_rad);
  int expected = 0;
  for (int v = 0; v < 120; ++v) {
    for (int u = 0; u < 160; ++u) {
      const double xn = (u + 0.5 - 80.0) / fx;
      const double yn = (v + 0.5 - 60.0) / fy;
      const double depth = 3.9 / xn;
      const double z = 3.0 - yn * depth;
      const bool hit = xn > 0.0 && depth <= p.max_depth_m && z >= 0.0 && z <= 10.0;
      expected += hit;
      EXPECT_EQ(all_inf(&f.xyz[3 * static_cast<std::size_t>(v * 160 + u)]), !hit) << u << ", " << v;
    }
  }
  EXPECT_EQ(f.valid_points, expected);
  EXPECT_EQ(f.no_return_points, 160 * 120 - expected);
}

// Open space is +Inf in all three coordinates (no return); an obstacle nearer than min_depth_m,
// or a return that noise pushes beyond max_depth_m, is NaN (no measurement), never +Inf.
TEST(DepthCamera, NoReturnIsInfAndTooNearIsNan) {
  DepthCameraParams p = level_camera();
  p.see_ground = false;
  DepthCamera cam(p, 1);
  DepthFrame f;
  const Eigen::Quaterniond level = Eigen::Quaterniond::Identity();
  for (bool world_frame : {true, false}) {
    p.points_in_world_frame = world_frame;
    DepthCamera c(p, 1);
    c.render(World(), Eigen::Vector3d(0.0, 0.0, 3.0), level, 0, &f);
    EXPECT_EQ(f.valid_points, 0);
    EXPECT_EQ(f.no_return_points, 160 * 120);
    for (int k = 0; k < 160 * 120; ++k) ASSERT_TRUE(all_inf(&f.xyz[3 * static_cast<std::size_t>(k)])) << k;
  }
  // A wall 0.1 m in front, nearer than min_depth_m 0.2, fills the view.
  const World near(WorldInfo{}, {Obstacle::box({0.2, 0.0}, {0.2, 40.0}, 10.0)});  // face at x = 0.1
  cam.render(near, Eigen::Vector3d(0.0, 0.0, 3.0), level, 0, &f);
  EXPECT_EQ(f.valid_points, 0);
  EXPECT_EQ(f.no_return_points, 0);
  for (int k = 0; k < 160 * 120; ++k) ASSERT_TRUE(all_nan(&f.xyz[3 * static_cast<std::size_t>(k)])) << k;
  // Part of the view: a wall at depths 0.1-0.2 m (x in [0.1, 0.2]) whose side face y = 0 is
  // 0.05 m to the right of the camera (image right is -y_W). A pixel whose ray is at y <= 0 at
  // depth 0.2 meets its front or its side nearer than min_depth_m (NaN); the others see nothing.
  const World half(WorldInfo{}, {Obstacle::box({0.15, -10.0}, {0.1, 20.0}, 10.0)});
  cam.render(half, Eigen::Vector3d(0.0, 0.05, 3.0), level, 0, &f);
  const double fx = 80.0 / std::tan(0.5 * p.horizontal_fov_rad);
  int nan_pixels = 0;
  for (int v = 0; v < 120; ++v) {
    for (int u = 0; u < 160; ++u) {
      const double xn = (u + 0.5 - 80.0) / fx;  // right, per metre of depth
      const bool on_wall = 0.05 - 0.2 * xn < 0.0;
      nan_pixels += on_wall ? 1 : 0;
      const float* q = &f.xyz[3 * static_cast<std::size_t>(v * 160 + u)];
      ASSERT_TRUE(on_wall ? all_nan(q) : all_inf(q)) << u << ", " << v;
    }
  }
  EXPECT_GT(nan_pixels, 160 * 120 / 4);
  EXPECT_EQ(f.no_return_points, 160 * 120 - nan_pixels);
  // A wall at depth 7.95 with sigma = 0.01 * 7.95^2 = 0.63 m: about half the returns are measured
  // beyond max_depth_m 8. They are NaN: there is something, just not measured.
  p.points_in_world_frame = true;
  p.depth_noise_coeff_per_m = 0.01;
  DepthCamera noisy(p, 5);
  const World far(WorldInfo{}, {Obstacle::box({8.05, 0.0}, {0.2, 40.0}, 20.0)});  // face at x = 7.95
  noisy.render(far, Eigen::Vector3d(0.0, 0.0, 6.0), level, 0, &f);
  nan_pixels = 0;
  for (int k = 0; k < 160 * 120; ++k) {
    const float* q = &f.xyz[3 * static_cast<std::size_t>(k)];
    ASSERT_FALSE(all_inf(q)) << k;
    nan_pixels += all_nan(q) ? 1 : 0;
  }
  EXPECT_EQ(f.no_return_points, 0);
  EXPECT_EQ(f.valid_points + nan_pixels, 160 * 120);
  EXPECT_NEAR(nan_pixels, 0.47 * 160 * 120, 0.05 * 160 * 120);  // P(N(7.95, 0.63) > 8) = 0.47
}

// The ray that a no-return pixel's index rebuilds through PinholeModel (what the mapping does,
// with the mount composed from the body pose as the mapping does) is the ray the camera cast:
// the directions to a wall's hits, pixel by pixel, then the same pixels with the wall gone.
TEST(DepthCamera, NoReturnPixelIndexRebuildsTheCamerasRay) {
  DepthCameraParams p;
  p.see_ground = false;
  p.position_B_m = Eigen::Vector3d(0.1, 0.05, 0.02);
  p.tilt_down_rad = 0.25;
  p.width_px = 64;  // not the defaults: width and height must not be mixed up
  p.height_px = 36;
  DepthCamera cam(p, 1);
  const Eigen::Vector3d p_WB(0.3, -0.2, 8.0);
  const Eigen::Quaterniond q_WB(Eigen::AngleAxisd(0.15, Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()) *
                                Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitX()));
  const World wall(WorldInfo{}, {Obstacle::box({3.0, 0.0}, {0.2, 40.0}, 30.0)});  // face at x = 2.9
  DepthFrame f;
  cam.render(wall, p_WB, q_WB, 0, &f);
  const int n = p.width_px * p.height_px;
  ASSERT_EQ(f.valid_points, n);  // every pixel sees the wall
  const Eigen::Vector3d p_WC = p_WB + q_WB * p.position_B_m;
  std::vector<Eigen::Vector3d> hit_dir_W(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    const float* q = &f.xyz[3 * static_cast<std::size_t>(k)];
    ASSERT_NEAR(q[0], 2.9, 1e-4);
    hit_dir_W[static_cast<std::size_t>(k)] = (Eigen::Vector3d(q[0], q[1], q[2]) - p_WC).normalized();
  }
  cam.render(World(), p_WB, q_WB, 0, &f);  // the wall gone
  ASSERT_EQ(f.no_return_points, n);
  const Eigen::Matrix3d R_WC = q_WB.toRotationMatrix() * optical_rotation_BC(p.tilt_down_rad);
  const PinholeModel model = PinholeModel::from_fov(p.width_px, p.height_px, p.horizontal_fov_rad, p.vertical_fov_rad);
  double worst_rad = 0.0;
  for (int k = 0; k < n; ++k) {
    ASSERT_TRUE(all_inf(&f.xyz[3 * static_cast<std::size_t>(k)])) << k;
    const Eigen::Vector3d rebuilt = R_WC * model.ray_C(k % p.width_px, k / p.width_px).normalized();
    const double angle = std::acos(std::min(1.0, rebuilt.dot(hit_dir_W[static_cast<std::size_t>(k)])));
    worst_rad = std::max(worst_rad, angle);
  }
  // float points 3-6 m away: 1e-6 rad; a half-pixel offset would be 1 / (2 fx) = 0.015 rad.
  EXPECT_LT(worst_rad, 1e-5);
  EXPECT_TRUE(R_WC.isApprox((f.q_WC).toRotationMatrix(), 1e-12));
}

TEST(DepthCamera, CameraFrameOutputAndTilt) {
  DepthCameraParams p = level_camera();
  p.points_in_world_frame = false;
  p.tilt_down_rad = 0.3;
  DepthCamera cam(p, 1);
  DepthFrame f;
  const double h = 1.0;
  cam.render(World(), Eigen::Vector3d(0.0, 0.0, h), Eigen::Quaterniond::Identity(), 0, &f);
  EXPECT_FALSE(f.world_frame);
  // Centre pixel pair straddles the optical axis, which hits the ground at range h / sin(tilt).
  const std::size_t centre = 3 * static_cast<std::size_t>(60 * 160 + 80);
  const double fy = 60.0 / std::tan(0.5 * p.vertical_fov_rad);
  const double fx = 80.0 / std::tan(0.5 * p.horizontal_fov_rad);
  const double xn = 0.5 / fx;
  const double yn = 0.5 / fy;
  // Ray (xn, yn, 1) in C; in W its downward component is yn cos(tilt) + sin(tilt).
  const double depth = h / (yn * std::cos(0.3) + std::sin(0.3));
  EXPECT_NEAR(f.xyz[centre + 2], depth, 1e-4);
  EXPECT_NEAR(f.xyz[centre + 0], xn * depth, 1e-4);
  EXPECT_NEAR(f.xyz[centre + 1], yn * depth, 1e-4);
  // The frame pose: optical axis tilted 0.3 rad down from +x_W.
  const Eigen::Vector3d axis_W = f.q_WC * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(axis_W.z(), -std::sin(0.3), 1e-12);
  EXPECT_NEAR(axis_W.x(), std::cos(0.3), 1e-12);
}

TEST(DepthCamera, DepthNoiseGrowsWithSquaredDepth) {
  DepthCameraParams p = level_camera();
  p.see_ground = false;
  p.points_in_world_frame = false;
  p.depth_noise_coeff_per_m = 0.005;
  DepthCamera cam(p, 3);
  WorldInfo info;
  const World wall(info, {Obstacle::box({4.1, 0.0}, {0.2, 40.0}, 10.0)});  // depth 4
  DepthFrame f;
  std::vector<double> err;
  for (int r = 0; r < 5; ++r) {
    cam.render(wall, Eigen::Vector3d(0.0, 0.0, 3.0), Eigen::Quaterniond::Identity(), 0, &f);
    for (int k = 0; k < 160 * 120; ++k) err.push_back(f.xyz[3 * static_cast<std::size_t>(k) + 2] - 4.0);
  }
  const double expected = 0.005 * 16.0;
  EXPECT_NEAR(stats(err).sd, expected, 0.03 * expected);
  EXPECT_NEAR(stats(err).mean, 0.0, 4.0 * expected / std::sqrt(err.size()));
}

}  // namespace
}  // namespace tabv::sim
