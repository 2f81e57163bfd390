#pragma once
/// @file
/// Parameters of the mapping pipeline (depth cloud -> filtered points -> OctoMap). See mapper.hpp
/// for what each stage does. The ESDF has its own options (esdf.hpp): the planner builds it.

#include <string>
#include <vector>

namespace tabv::mapping {

/// Mapping parameters. Every field is listed once in visit() with its unit, range and a one-line
/// doc; the config loader, ParamSet::load() and IsValid() all use that list.
struct MappingParams {
  // ---- the cloud -------------------------------------------------------------------------------
  /// Points nearer to the sensor than this are dropped (the camera's own blind zone, rotor blades).
  double min_range_m = 0.2;
  /// Points farther than this are not inserted as obstacles; their ray still clears free space up
  /// to max_range_m (OctoMap's maxrange convention).
  double max_range_m = 8.0;
  /// Voxel-grid leaf of the PCL downsampling (one point per leaf, the centroid). Equal to the map
  /// resolution: finer adds rays without adding information.
  double downsample_leaf_m = 0.1;
  /// A cloud with more points than this (width * height) is dropped as malformed.
  int max_points = 200000;
  /// Camera mount in the body frame B (the simulator's depth.position_B_m / tilt_down_rad). Used
  /// for the ray origin, and for the points when the cloud's frame_id is "camera".
  std::vector<double> camera_position_B_m{0.1, 0.0, 0.0};
  double camera_tilt_down_rad = 0.0;
  /// The camera's image size and fields of view (the simulator's depth.width_px, height_px,
  /// horizontal_fov_rad, vertical_fov_rad; the model is tabv::sim::PinholeModel). Used to rebuild
  /// the ray of a pixel without a return from its index; a cloud of another width x height is
  /// reported and its no-return pixels are not used.
  int camera_width_px = 160;
  int camera_height_px = 120;
  double camera_horizontal_fov_rad = 1.5184364492350666;  // 87 deg
  double camera_vertical_fov_rad = 1.0122909661567112;    // 58 deg
  /// A pixel without a return (+Inf in all three coordinates: nothing within the camera's maximum
  /// depth) clears its ray from the sensor this far (cut at max_range_m), with no hit; 0 = such
  /// pixels are ignored. The camera's limit is a depth along its optical axis, and a pixel's range
  /// is at least its depth, so up to the camera's max depth (8 m) is known free. 3 m keeps the
  /// insertion within its 5 ms: the far voxels of long rays are new to the octree each frame
  /// (mapping README, "No-return rays").
  double no_return_range_m = 3.0;
  /// No-return pixels are used on every no_return_pixel_stride-th row and column only, the
  /// sub-grid moving by one pixel each cloud (every pixel once in stride^2 clouds): free space needs
  /// no full-resolution rays, and at 8 m each one visits about 80 voxels (1 = every pixel).
  int no_return_pixel_stride = 4;

  // ---- ground ----------------------------------------------------------------------------------
  /// Height of the floor in W.
  double ground_height_m = 0.0;
  /// Points below ground_height_m + ground_height_tolerance_m are floor: their rays clear free
  /// space but they never become obstacles (a driving vehicle would otherwise block itself on
  /// its own floor, seen at a grazing angle, with depth noise and a pitching camera).
  double ground_height_tolerance_m = 0.1;

  // ---- the occupancy map (OctoMap log-odds) -----------------------------------------------------
  double voxel_size_m = 0.1;
  /// Probability of a hit / a miss (ray passing) of one measurement; OctoMap's defaults are 0.7 / 0.4.
  double prob_hit = 0.7;
  double prob_miss = 0.4;
  /// Log-odds clamping, as probabilities: how sure a cell can get, so that it can change again.
  double clamping_min = 0.12;
  double clamping_max = 0.97;
  /// A cell is occupied above this probability.
  double occupancy_threshold = 0.5;

  // ---- time ------------------------------------------------------------------------------------
  /// A cloud is used only if a pose lies within this time of its stamp on each side it is
  /// interpolated from (or, beyond the newest pose, within this time of it).
  double pose_tolerance_s = 0.05;
  /// Poses older than this (behind the newest) are forgotten.
  double pose_buffer_s = 2.0;
  /// The occupancy topic is published at most at this rate (and only when the map changed).
  double publish_rate_hz = 2.0;

  /// Lists every field: v(key, field, {unit, min, max, doc}). Compatible with tabv::ParamSet.
  template <class V>
  void visit(V& v) {
    v("min_range_m", min_range_m, {"m", 0.0, 100.0, "points nearer than this are dropped"});
    v("max_range_m", max_range_m, {"m", 0.1, 100.0, "obstacle range; farther rays only clear free space"});
    v("downsample_leaf_m", downsample_leaf_m, {"m", 0.01, 2.0, "PCL voxel-grid leaf size"});
    v("max_points", max_points, {"", 1.0, 1.0e7, "larger clouds are dropped as malformed"});
    v("camera_position_B_m", camera_position_B_m, {"m", -10.0, 10.0, "camera position in the body frame"});
    v("camera_tilt_down_rad", camera_tilt_down_rad, {"rad", -1.6, 1.6, "camera tilt down about y_B"});
    v("camera_width_px", camera_width_px, {"px", 1.0, 4096.0, "image width of the organised cloud"});
    v("camera_height_px", camera_height_px, {"px", 1.0, 4096.0, "image height of the organised cloud"});
    v("camera_horizontal_fov_rad", camera_horizontal_fov_rad, {"rad", 1e-3, 3.1, "camera horizontal field of view"});
    v("camera_vertical_fov_rad", camera_vertical_fov_rad, {"rad", 1e-3, 3.1, "camera vertical field of view"});
    v("no_return_range_m", no_return_range_m,
      {"m", 0.0, 100.0, "a no-return (+Inf) pixel clears its ray this far (<= max_range_m); 0 = off"});
    v("no_return_pixel_stride", no_return_pixel_stride,
      {"px", 1.0, 64.0, "no-return rays on every n-th row and column (moving each cloud)"});
    v("ground_height_m", ground_height_m, {"m", -100.0, 100.0, "floor height in the world frame"});
    v("ground_height_tolerance_m", ground_height_tolerance_m,
      {"m", 0.0, 2.0, "points below floor + this never become obstacles"});
    v("voxel_size_m", voxel_size_m, {"m", 0.02, 2.0, "OctoMap resolution"});
    v("prob_hit", prob_hit, {"", 0.5, 0.999, "occupancy probability of a hit"});
    v("prob_miss", prob_miss, {"", 0.001, 0.5, "occupancy probability of a pass-through"});
    v("clamping_min", clamping_min, {"", 0.001, 0.5, "lower probability clamp"});
    v("clamping_max", clamping_max, {"", 0.5, 0.999, "upper probability clamp"});
    v("occupancy_threshold", occupancy_threshold, {"", 0.001, 0.999, "a cell is occupied above this"});
    v("pose_tolerance_s", pose_tolerance_s, {"s", 0.0, 10.0, "largest cloud-to-pose time gap"});
    v("pose_buffer_s", pose_buffer_s, {"s", 0.01, 600.0, "how long poses are kept"});
    v("publish_rate_hz", publish_rate_hz, {"Hz", 0.01, 100.0, "highest occupancy publish rate"});
  }

  /// True if every field is in its range and the fields are consistent; otherwise writes
  /// "<field>: <reason>" to *error (if not null).
  /// Constraints between fields; writes "<field>: <reason>" and returns false when one fails.
  bool check_consistency(std::string* error) const;
  bool IsValid(std::string* error) const;
};

}  // namespace tabv::mapping
