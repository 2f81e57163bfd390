{vehicle_file: config/vehicle.yaml, rate_hz: 1000, cutoff_hz: 12, enabled: true, stale_command_timeout_s: 0.05,
  sensor_timeout_s: 0.02, gyro_max_radps: 34.9, rotor_speed_max_rpm: 30000, aerial_max_compensation_roll_Nm: 0.5,
  aerial_max_compensation_pitch_Nm: 0.5, aerial_max_compensation_yaw_Nm: 0.1, terrestrial_max_compensation_roll_Nm: 0,
  terrestrial_max_compensation_pitch_Nm: 0.5, terrestrial_max_compensation_yaw_Nm: 0.05, compensation_bound_rate_Nm_per_s: 10,
  fallback_thrust_ratio: 0.9, fallback_rate_damping_per_s: 10, status_period_s: 0.1, lockstep_control_period_s: 0,
  lockstep_timeout_s: 0.05}
