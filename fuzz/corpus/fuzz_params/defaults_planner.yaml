vehicle_file: config/vehicle.yaml
check_rate_hz: 10
status_period_s: 1
esdf_max_distance_m: 2
unknown_is_occupied: false
planner: proposed
limits: {max_speed_mps: 2, max_accel_mps2: 2, max_heading_rate_radps: 1.5, max_heading_accel_radps2: 3,
  safety_distance_m: 0.5, vehicle_radius_m: 0.35, escape_min_clearance_m: 0.2, ground_height_m: 0, max_flight_height_m: 3,
  allow_reverse: false}
search: {primitive_duration_s: 0.5, accel_levels: 5, yaw_rate_levels: 5, aerial_accel_levels: 3, limit_fraction: 0.8,
  min_turn_speed_mps: 0.2, aerial_cost_per_s: 1, takeoff_cost_s: 1, reverse_cost_per_s: 1, heuristic_weight: 2,
  heuristic_resolution_m: 0.25, heuristic_extent: 1.5, position_resolution_m: 0.2, yaw_resolution_rad: 0.3927,
  speed_resolution_mps: 0.5, goal_tolerance_m: 0.4, goal_heading_tolerance_rad: 0.5, max_landing_height_m: 2,
  collision_checks_per_primitive: 8, max_expansions: 200000, max_time_s: 1}
refiner: {weight_time: 5, weight_state: 6, weight_collision: 100, weight_nonholonomic: 5, weight_energy: 0.01,
  ground_height_weight_per_m2: 1000, limit_margin: 0.85, ground_vertical_accel_weight_s4pm2: 1000, samples_per_piece: 16,
  min_heading_speed_mps: 0.05, rest_accel_mps2: 1, max_iterations: 300, max_solver_time_s: 0.5, function_tolerance: 1e-06,
  gradient_tolerance: 1e-08, lbfgs_rank: 16}
verify: {limit_tolerance: 1.05, ground_height_tolerance_m: 0.05, sample_period_s: 0.01, min_heading_speed_mps: 0.1,
  normal_force_tolerance_N: 0.1}
retry: {max_attempts: 4, retime_scale: 1.15, relaxed_time_scale: 1.5, reseed_clearance_m: 0.2, narrow_clearance_margin_m: 0.1}
replan: {replan_period_s: 2, lookahead_s: 0.6, collision_check_horizon_s: 4, collision_check_step_s: 0.05,
  collision_check_margin_m: 0.1, min_replan_interval_s: 0.5, retry_interval_s: 1, window_margin_m: 4,
  esdf_resolution_m: 0.1, goal_reached_m: 0.3}
previous: {max_curvature_per_m: 0.5, weight_curvature: 5, min_curvature_speed_mps: 0.05, align_end_headings: false}
