{vehicle_file: config/vehicle.yaml, outer_rate_hz: 200, kp_xy_per_s2: 6, kp_z_per_s2: 6, kv_xy_per_s: 5.88,
  kv_z_per_s: 5.88, max_feedback_accel_mps2: 6, max_tilt_rad: 0.5236, inner_rate_hz: 1000, attitude_p_roll_pitch_per_s: 20,
  attitude_p_yaw_per_s: 20, max_rate_roll_pitch_radps: 3.84, max_rate_yaw_radps: 3.49, yaw_rate_feedforward: false,
  body_rate_feedforward: false, rate_p_roll_pitch_per_s: 39.2, rate_i_roll_pitch_per_s2: 20, rate_d_roll_pitch: 0,
  rate_p_yaw_per_s: 39.2, rate_i_yaw_per_s2: 40, rate_integrator_limit_radps2: 20, d_term_cutoff_hz: 30,
  ground_vertical_thrust_ratio: 0.5, ground_max_tilt_rad: 0.4363, mode_switch_height_m: 0.1, status_period_s: 0.1,
  terrestrial_thrust_N: 4.5}
