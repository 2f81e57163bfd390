{goals_file: config/goals/heading_goals.yaml, start_delay_s: 0.5}
