{world_file: config/worlds/empty.yaml, start_x_m: 0.0, start_y_m: 0.0, start_yaw_rad: 0.0,
  wait_control_command: true, wait_planner: true, wait_mission: true, planner_period_s: 0.1,
  lockstep_timeout_s: 2.0}
