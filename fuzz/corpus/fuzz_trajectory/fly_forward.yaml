# From hovering at (0, 0, 1): 1.5 m forward in 4 s (a rest-to-rest quintic, x = 1.5 (10 s^3 -
# 15 s^4 + 6 s^5), s = t / 4), then hold. The depth camera looks at the pillars world's obstacles
# ahead (config/worlds/pillars.yaml) all the way.
yaw_policy: constant
yaw_rad: 0.0
pieces:
  - {duration_s: 4.0, mode: aerial, coeffs: [[0.0, 0.0, 1.0], [0, 0, 0], [0, 0, 0], [0.234375, 0, 0], [-0.087890625, 0, 0], [0.0087890625, 0, 0]]}
  - {duration_s: 20.0, mode: aerial, coeffs: [[1.5, 0.0, 1.0]]}
