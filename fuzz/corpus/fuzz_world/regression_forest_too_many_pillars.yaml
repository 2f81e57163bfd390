# found by fuzz_world: density x area overflowed the pillar count (std::length_error from reserve)
bounds_m: {min_xy: [-1e4, -1e4], max_xy: [1e4, 1e4]}
ceiling_m: 2.5
start_xy_m: [-9000, 0]
goal_xy_m: [9000, 0]
grid_cell_m: 0.001
forest: {seed: 7, pillar_density_per_m2: 10, pillar_width_m: [0.001, 0.002], cylinder_fraction: 0.5, low_pillar_fraction: 0.5, low_height_m: [0.5, 1], tall_height_m: [3, 4], fence_count: 100, fence_height_m: 1, fence_thickness_m: 0.001, clear_radius_m: 0, min_gap_m: 0}
