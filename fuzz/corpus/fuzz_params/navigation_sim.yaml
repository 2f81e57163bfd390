{world_file: config/worlds/forest20.yaml, start_x_m: -8.0, start_y_m: 0.0, wait_control_command: true,
  wait_mapping: true, wait_planner: true, wait_mission: true, planner_period_s: 0.1,
  lockstep_timeout_s: 10.0}
