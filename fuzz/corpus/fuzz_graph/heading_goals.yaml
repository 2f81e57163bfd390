# The paper's Fig. 5 planning comparison (Sec. VI-B.1): terrestrial goals with headings
# (config/goals/heading_goals.yaml) in an open world, each planned by the planner component
# (param planner: proposed, or previous for the RA-L 2022-style baseline) and tracked by NMPC +
# INDI in the simulator. No mapping: the open world is free space for the planner.
#   sim -> odom -> planner -> trajectory -> nmpc -> indi -> sim;  mission -> goal -> planner
#   build/bin/tabv bench control --case heading-goals --planner proposed|previous [--json FILE]
graph: heading_goals
clock: sim
components:
  - name: sim
    library: tabv_sim_component
    params:
      world_file: config/worlds/empty.yaml
      start_x_m: 0.0
      start_y_m: 0.0
      start_yaw_rad: 0.0
      wait_control_command: true
      wait_planner: true             # each planner and mission check done before the next step:
      wait_mission: true             # planning takes no sim time, runs repeat
      planner_period_s: 0.1          # = the planner's 1 / check_rate_hz and the mission's check_period_s
      lockstep_timeout_s: 2.0
  - name: planner
    library: tabv_planner_component
    params:
      planner: proposed
      search: {max_time_s: 10.0}
      refiner: {max_solver_time_s: 10.0}
      limits: {max_speed_mps: 1.5, max_accel_mps2: 1.5}   # as config/navigation.yaml
  - name: mission
    library: tabv_mission_component
    params:
      goals_file: config/goals/heading_goals.yaml
      start_delay_s: 0.5
  - name: nmpc
    library: tabv_nmpc_component
  - name: indi
    library: tabv_indi_component
    params:
      lockstep_control_period_s: 0.005
      lockstep_timeout_s: 0.5
