{vehicle_file: config/vehicle.yaml, start_delay_s: 0.5, status_period_s: 0.5, check_period_s: 0.1}
