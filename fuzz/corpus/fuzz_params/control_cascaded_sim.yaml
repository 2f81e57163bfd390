{sim_file: sim_bench.yaml, lockstep_timeout_s: 0.5}
