# A small hand-made world: a few boxes and cylinders in front of the start, one low enough to fly
# over, and a wall that must be flown over.
name: pillars
bounds_m: {min_xy: [-5, -5], max_xy: [15, 5]}
ceiling_m: 2.5
start_xy_m: [0, 0]
goal_xy_m: [12, 0]
boxes:
  - {center_xy_m: [3.0, 1.0], size_xy_m: [1.0, 1.0], height_m: 3.0}
  - {center_xy_m: [5.0, -1.5], size_xy_m: [0.8, 1.6], height_m: 1.0, yaw_rad: 0.4}
  - {center_xy_m: [8.0, 0.0], size_xy_m: [0.2, 10.0], height_m: 1.0}   # wall across the map
cylinders:
  - {center_xy_m: [4.0, -0.5], radius_m: 0.3, height_m: 3.0}
  - {center_xy_m: [10.0, 1.0], radius_m: 0.5, height_m: 0.9}
