# Autonomous navigation in an unknown forest (the paper's Sec. VI-C): the map starts empty; the
# depth camera's clouds build it as the vehicle goes, and the planner drives where it can and flies
# over what it cannot drive around (the fence across the map).
#   sim -> cloud, odom -> mapping -> occupancy -> planner -> trajectory -> nmpc -> indi -> sim
#   mission (goal sequencer) -> goal -> planner
#   build/bin/tabv run config/navigation.yaml [--seed S] [--realtime]
graph: navigation
clock: sim
components:
  - name: sim
    library: tabv_sim_component
    params:
      world_file: worlds/forest20.yaml
      # The realistic plant (issue 14): seeded mass, inertia, thrust and centre-of-mass errors,
      # rotor drag, ground effect, 10 ms odometry and 5 ms command latency, IMU vibration
      # (components/sim/README.md). `plant: ideal` is the controllers' own model: INDI's
      # lockstep_odometry_latency_s below must then be 0 (tabv run refuses a mismatch);
      # `tabv run ... --plant ideal` switches both.
      plant: realistic
      start_x_m: -8.0
      start_y_m: 0.0
      wait_control_command: true
      wait_mapping: true             # each cloud's map is out by the planner's next check, and each
      wait_planner: true             # check done before the next step: perception and planning take
                                     # no sim time, runs repeat
      wait_mission: true
      planner_period_s: 0.1          # = the planner's 1 / check_rate_hz and the mission's check_period_s
      lockstep_timeout_s: 10.0       # the most the simulator allows: planning on a loaded machine (CI)
  - name: mapping
    library: tabv_mapping_component
    params:
      publish_rate_hz: 4.0
  - name: planner
    library: tabv_planner_component
    params:
      # Iteration budgets, not wall-time ones, so that a loaded machine plans the same trajectories
      # (the simulator waits for the planner; see wait_planner above).
      search: {max_time_s: 10.0}
      # One MINCO piece per search primitive (the planner's default merges 3, which the planning
      # benchmark measures). With 3, the refiner moved the takeoff of the fence20 test (seed 1) to
      # 0.68 m before the fence, and the realistic plant's wheel hit the fence in that climb. Over
      # 50 forest20 seeds (realistic plant, 2026-12-25): 45 goals with 1, 47 with 3, 43 with 3 and
      # fix_mode_switches.
      refiner: {max_solver_time_s: 10.0, primitives_per_piece: 1}
      # Gentler than the planner's defaults. On the ground the thrust pitches by sin(theta) =
      # m a_l / T (eq. 9; 0.91 kg, about 4.5 N): at 1.5 m/s^2 that is 18 deg, and braking with the
      # tracking error on top tipped the rotor tips (0.23 m out, 0.12 m up) onto the floor
      # (fence20, seed 1); 1.0 m/s^2 keeps about 12 deg. 0.6 m from obstacles leaves room for a
      # map that is only as good as the last frames.
      limits: {max_speed_mps: 1.5, max_accel_mps2: 1.0, safety_distance_m: 0.6}
      # A new trajectory starts this far ahead on the one in force. In lockstep the simulator
      # waits for the planner, so planning takes no sim time and the lookahead need not cover it
      # (the default 0.6 s is for the wall clock); until the new one starts the NMPC tracks the old.
      # replan.geofence (the area plans stay in) is not set here: tabv run and bench_navigation set
      # it to the world's bounds, so that the fence across fence20 is flown over, not driven around.
      replan: {lookahead_s: 0.2}
      # The camera sees a pillar's front face; unknown voxels within 0.3 m of an occupied one are
      # obstacles, so that plans keep clear of the unseen sides (with it, 42 of the first 47
      # benchmark worlds against 34; collisions were the cause of every failure). When no plan is
      # found with it, the planner plans on the map as seen.
      unknown_near_occupied_m: 0.3
  - name: mission
    library: tabv_mission_component
    params:
      goals_file: goals/forest20.yaml
      start_delay_s: 0.5
  - name: nmpc
    library: tabv_nmpc_component
    params:
      # Normal-force margin of the terrestrial stages (the default 0.5 N is for the controllers' own
      # model). On the realistic plant the rotors' thrust errors (+-5 %) and the ground effect give
      # up to about 1 N of lift the model does not have: driving at 0.5 N the wheels left the floor
      # in turns, the measured contact chattered (32 mode switches in 0.3 s) and the vehicle tipped
      # into a pillar (seed 16). 2 N is 22 % of the weight.
      min_normal_force_N: 2.0
  - name: indi
    library: tabv_indi_component
    params:
      lockstep_control_period_s: 0.005
      lockstep_odometry_latency_s: 0.01  # = the realistic plant's odometry latency (checked by tabv run)
      lockstep_timeout_s: 5.0        # a loaded machine can hold the NMPC thread for longer than 0.5 s
