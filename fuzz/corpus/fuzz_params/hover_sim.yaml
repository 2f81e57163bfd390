{start_hovering: true, start_z_m: 1.0, world_file: config/worlds/empty.yaml, wait_control_command: true,
  lockstep_timeout_s: 0.5}
