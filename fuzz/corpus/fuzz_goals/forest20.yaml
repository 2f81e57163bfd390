# Goals of the navigation demo in config/worlds/forest20.yaml: across the fence at x = 0 to the far
# side, arriving on the ground heading +x. Format: components/mission/README.md.
on_unreachable: stop
default_timeout_s: 90
goals:
  - {position_m: [8.0, 0.0, 0.0], heading_rad: 0.0, modes: terrestrial, tolerance_m: 0.5, heading_tolerance_rad: 0.6}
