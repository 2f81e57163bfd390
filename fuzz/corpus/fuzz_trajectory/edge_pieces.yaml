# edge case: modes, directions, six coefficients, tiny and long pieces
yaw_policy: constant
yaw_rad: -100
pieces:
  - {duration_s: 1e-6, mode: terrestrial, direction: -1, coeffs: [[0, 0, 0], [1, 0, 0]]}
  - {duration_s: 1e6, mode: aerial, direction: 1, coeffs: [[1e300, 0, 1], [0, 0, 0], [0, 0, 0], [0, 0, 0], [0, 0, 0], [-1e300, 1, 1]]}
  - {duration_s: 2, mode: terrestrial, coeffs: [[0, 0, 0]]}
