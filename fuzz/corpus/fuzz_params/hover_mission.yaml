{trajectory_file: config/trajectories/hover_1m.yaml, start_delay_s: 0.0}
