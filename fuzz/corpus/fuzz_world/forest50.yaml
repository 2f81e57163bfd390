# 50 m x 50 m random forest of the paper's planning benchmark (Sec. VI-C: "50m x 50m dense simulation
# environment"), with the RA-L 2022 generator's density (0.2 pillars/m^2) and widths (0.8-1.2 m).
# A fraction of pillars is low enough to fly over; the rest and the fence force detours or flight.
name: forest50
bounds_m: {min_xy: [-25, -25], max_xy: [25, 25]}
ceiling_m: 2.5
start_xy_m: [-23, -23]
goal_xy_m: [23, 23]
forest:
  seed: 1
  pillar_density_per_m2: 0.2
  pillar_width_m: [0.8, 1.2]
  cylinder_fraction: 0.5
  low_pillar_fraction: 0.3
  low_height_m: [0.8, 1.25]
  tall_height_m: [3.5, 5.0]
  fence_count: 1
  fence_height_m: 1.0
  fence_thickness_m: 0.2
  clear_radius_m: 2.0
  min_gap_m: 0.5
