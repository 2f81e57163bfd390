vehicle_file: config/vehicle.yaml
horizon_steps: 20
step_s: 0.07
control_rate_hz: 200
weight_position: [8000, 8000, 300]
weight_attitude: [400, 400, 400, 400]
weight_velocity: [100, 100, 100]
weight_angular_velocity: [10, 10, 50]
weight_thrust: 0.5
weight_torque_xy: 0.1
weight_torque_z: 0.2
terminal_weight_scale: 1
max_position_error_m: 2
min_normal_force_N: 0.5
enable_normal_force_constraint: true
max_qp_iterations: 500
prepare_time_tolerance_s: 0.001
max_shift_s: 0.2
stale_state_timeout_s: 0.05
max_cost: 1000000000
fallback_max_age_s: 0.3
safe_attitude_gain_radps2: 60
safe_rate_gain_radps: 12
status_period_s: 0.1
terrestrial_thrust_N: 4.5
