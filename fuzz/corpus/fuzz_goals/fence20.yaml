# Goal of the CI navigation test in config/worlds/fence20.yaml: over the fence, on the ground at
# the far side (no arrival heading: the planner arrives along its approach).
on_unreachable: stop
default_timeout_s: 60
goals:
  - {position_m: [8.0, 0.0, 0.0], modes: terrestrial, tolerance_m: 0.5}
