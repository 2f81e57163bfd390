# Flat ground, no obstacles (controller tests, lemniscate tracking).
name: empty
bounds_m: {min_xy: [-20, -20], max_xy: [20, 20]}
ceiling_m: 3.0
start_xy_m: [0, 0]
