{goals_file: config/goals/forest20.yaml, start_delay_s: 0.5}
