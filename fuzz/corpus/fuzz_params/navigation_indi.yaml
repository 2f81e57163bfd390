{lockstep_control_period_s: 0.005, lockstep_timeout_s: 5.0}
