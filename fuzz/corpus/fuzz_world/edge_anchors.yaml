# edge case: anchors, aliases and a merge key
bounds_m: &b {min_xy: &lo [-1, -1], max_xy: [1, 1]}
boxes:
  - &box {center_xy_m: *lo, size_xy_m: [1e4, 1e4], height_m: 1e4, yaw_rad: -100, base_z_m: 1e4}
  - *box
  - {<<: *box, yaw_rad: 1}
cylinders: [{center_xy_m: [1e300, -1e300], radius_m: 1e4, height_m: 0.001}]
