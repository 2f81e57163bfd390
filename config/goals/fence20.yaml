# Goal of the CI navigation test in config/worlds/fence20.yaml: over the fence, on the ground at
# the far side heading +x.
on_unreachable: stop
default_timeout_s: 60
goals:
  - {position_m: [8.0, 0.0, 0.0], heading_rad: 0.0, modes: terrestrial, tolerance_m: 0.5, heading_tolerance_rad: 0.6}
