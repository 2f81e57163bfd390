# The short navigation of the CI test: 16 m from start to goal across a full-width 1 m fence that
# must be flown over, with a few pillars beside the way (driven around, never in the straight line).
name: fence20
bounds_m: {min_xy: [-10, -6], max_xy: [10, 6]}
ceiling_m: 2.5
start_xy_m: [-8, 0]
goal_xy_m: [8, 0]
boxes:
  - {center_xy_m: [0.0, 0.0], size_xy_m: [0.2, 12.0], height_m: 1.0}   # the fence, across the map
  - {center_xy_m: [-4.0, 2.5], size_xy_m: [1.0, 1.0], height_m: 3.0}
  - {center_xy_m: [4.0, -2.5], size_xy_m: [1.0, 1.0], height_m: 3.0}
cylinders:
  - {center_xy_m: [-3.0, -2.5], radius_m: 0.5, height_m: 3.0}
  - {center_xy_m: [5.0, 2.5], radius_m: 0.5, height_m: 3.0}
