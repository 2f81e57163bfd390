# The paper's Fig. 5 test (Sec. VI-B.1): terrestrial goals with arrival headings, arranged so that
# the straight line to the next goal points behind or beside the vehicle as it arrives. The vehicle
# starts at the origin heading +x (config/heading_goals.yaml). Goal k's heading and goal k+1's
# bearing from it: start -> 1 behind, 1 -> 2 behind, 2 -> 3 beside, 3 -> 4 behind, 4 -> 5 beside.
on_unreachable: skip          # report what every goal does, also after a miss
default_timeout_s: 40
goals:
  - {position_m: [-3.0, 0.0, 0.0], heading_rad: 1.5708, modes: terrestrial, tolerance_m: 0.4, heading_tolerance_rad: 0.5}   # behind the start
  - {position_m: [-3.0, -3.0, 0.0], heading_rad: 0.0, modes: terrestrial, tolerance_m: 0.4, heading_tolerance_rad: 0.5}    # behind goal 1
  - {position_m: [-3.0, 0.5, 0.0], heading_rad: 3.1416, modes: terrestrial, tolerance_m: 0.4, heading_tolerance_rad: 0.5}  # beside goal 2
  - {position_m: [1.0, 0.5, 0.0], heading_rad: 1.5708, modes: terrestrial, tolerance_m: 0.4, heading_tolerance_rad: 0.5}   # behind goal 3
  - {position_m: [4.0, 0.5, 0.0], heading_rad: 0.0, modes: terrestrial, tolerance_m: 0.4, heading_tolerance_rad: 0.5}      # beside goal 4
