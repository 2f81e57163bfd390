# Hold (0, 0, 1) for 20 s in the air.
yaw_policy: constant
yaw_rad: 0.0
pieces:
  - {duration_s: 20.0, mode: aerial, coeffs: [[0.0, 0.0, 1.0]]}
