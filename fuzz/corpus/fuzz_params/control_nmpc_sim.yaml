{sim_file: sim_bench.yaml, wait_control_command: true, lockstep_timeout_s: 0.5}
