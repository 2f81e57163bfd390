planner: proposed
search: {max_time_s: 10.0}
refiner: {max_solver_time_s: 10.0}
limits: {max_speed_mps: 1.5, max_accel_mps2: 1.5}
