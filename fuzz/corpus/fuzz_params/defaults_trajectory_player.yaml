{start_delay_s: 0.5}
