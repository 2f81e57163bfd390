min_range_m: 0.2
max_range_m: 8
downsample_leaf_m: 0.1
max_points: 200000
camera_position_B_m: [0.1, 0, 0]
camera_tilt_down_rad: 0
ground_height_m: 0
ground_height_tolerance_m: 0.1
voxel_size_m: 0.1
prob_hit: 0.7
prob_miss: 0.4
clamping_min: 0.12
clamping_max: 0.97
occupancy_threshold: 0.5
pose_tolerance_s: 0.05
pose_buffer_s: 2
publish_rate_hz: 2
