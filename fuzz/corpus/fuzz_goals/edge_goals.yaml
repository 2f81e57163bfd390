# edge case: every key, extremes of the ranges
on_unreachable: stop
default_timeout_s: 0.1
goals:
  - {position_m: [1e5, -1e5, 0], heading_rad: -100, modes: aerial, tolerance_m: 0.01, heading_tolerance_rad: 0.001, timeout_s: 1e6}
  - {position_m: [0, 0, 0], modes: any}
  - position_m: [.nan, 0, 0]
