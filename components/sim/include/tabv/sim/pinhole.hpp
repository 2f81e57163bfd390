#pragma once
/// @file
/// The depth camera's geometry: its pinhole model and its mount. Header-only (Eigen), so that the
/// simulator's DepthCamera, which casts a ray per pixel, and the mapping, which rebuilds the ray
/// of a pixel without a return from its index in the organised cloud, use the same formula
/// without the mapping linking the simulator (it comes with tabv::sim_world's include path).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>

namespace tabv::sim {

/// Pinhole camera with its principal point at the image centre and the focal lengths from the
/// fields of view: f_x = (w / 2) / tan(hfov / 2), f_y = (h / 2) / tan(vfov / 2). Pixel (u, v)
/// (column u from the left, row v from the top; index v * w + u in the organised cloud) looks
/// through its centre (u + 1/2, v + 1/2), so the outermost pixel centres lie half a pixel inside
/// the fields of view.
struct PinholeModel {
  int width_px = 0;
  int height_px = 0;
  double fx = 0.0;
  double fy = 0.0;
  double cx = 0.0;
  double cy = 0.0;

  static PinholeModel from_fov(int width_px, int height_px, double horizontal_fov_rad, double vertical_fov_rad) {
    PinholeModel m;
    m.width_px = width_px;
    m.height_px = height_px;
    m.fx = 0.5 * width_px / std::tan(0.5 * horizontal_fov_rad);
    m.fy = 0.5 * height_px / std::tan(0.5 * vertical_fov_rad);
    m.cx = 0.5 * width_px;
    m.cy = 0.5 * height_px;
    return m;
  }

  /// Ray through the centre of pixel (u, v) in the optical frame C (z forward, x right, y down),
  /// scaled to z = 1: the point at depth d (along the optical axis) is d * ray_C(u, v), and its
  /// norm is the range per metre of depth.
  Eigen::Vector3d ray_C(int u, int v) const { return {(u + 0.5 - cx) / fx, (v + 0.5 - cy) / fy, 1.0}; }
};

/// Rotation from the optical frame C (z forward, x right, y down) to the body frame B (x forward,
/// y left, z up) for a camera looking along x_B and tilted down by tilt_down_rad (a positive
/// rotation about y_B).
inline Eigen::Matrix3d optical_rotation_BC(double tilt_down_rad) {
  Eigen::Matrix3d R_B_opt;  // optical axes in B: z_C = x_B, x_C = -y_B, y_C = -z_B
  // clang-format off
  R_B_opt << 0,  0, 1,
            -1,  0, 0,
             0, -1, 0;
  // clang-format on
  return Eigen::AngleAxisd(tilt_down_rad, Eigen::Vector3d::UnitY()).toRotationMatrix() * R_B_opt;
}

}  // namespace tabv::sim
