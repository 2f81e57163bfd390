vehicle_file: config/vehicle.yaml
start_x_m: 0
start_y_m: 0
start_z_m: 0
start_yaw_rad: 0
start_hovering: false
lockstep: true
lockstep_timeout_s: 0.05
wait_control_command: false
wait_mapping: false
wait_planner: false
wait_mission: false
planner_period_s: 0.1
startup_wait_s: 0.3
status_period_s: 1
disturbance_torque_B_Nm: [0, 0, 0]
disturbance_force_W_N: [0, 0, 0]
disturbance_start_s: 0
