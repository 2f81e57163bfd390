# found by fuzz_world (timeout): 1000 pillars that do not fit, checked against every placed one
name: forest50
bounds_m: {min_xy: [-25, -25], max_xy: [25, 25]}
ceiling_m: 2.5
start_xy_m: [-23, -23]
goal_xy_m: [23, 23]
forest:
  seed: 1
  pillar_density_per_m2: 0.4
  pillar_width_m: [0.8, 1.2]
  cylinder_fraction: 0.5
  low_pillar_fraction: 0.3
  low_height_m: [0.8, 1.25]
  tall_height_m: [3.5, 5.0]
  fence_count: 0
  fence_height_m: 1.0
  fence_thickness_m: 0.2
  clear_radius_m: 2.9
  min_gap_m: 0.5
