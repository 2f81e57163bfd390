# 20 m x 20 m map of the RA-L 2022 TABV simulator (80 pillars, one 1 m fence across the map at x = 0,
# start (-8, 0)), here with tall pillars as well so the planner must mix driving, detours and flight.
name: forest20
bounds_m: {min_xy: [-10, -10], max_xy: [10, 10]}
ceiling_m: 2.5
start_xy_m: [-8, 0]
goal_xy_m: [8, 0]
forest:
  seed: 1
  pillar_density_per_m2: 0.2
  pillar_width_m: [0.8, 1.2]
  cylinder_fraction: 0.5
  low_pillar_fraction: 0.5
  low_height_m: [0.8, 1.25]
  tall_height_m: [3.0, 4.0]
  fence_count: 1
  fence_height_m: 1.0
  fence_thickness_m: 0.2
  clear_radius_m: 2.0
  min_gap_m: 0.6
