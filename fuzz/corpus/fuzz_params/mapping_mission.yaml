{trajectory_file: components/mapping/test/data/fly_forward.yaml, start_delay_s: 0.0}
