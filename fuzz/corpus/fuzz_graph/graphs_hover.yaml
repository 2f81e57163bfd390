# Closed loop in simulation: the vehicle starts hovering at 1 m and holds it.
# sim -> (odom) -> nmpc -> (control_cmd) -> indi -> (rotor_thrust_cmd) -> sim, in sim-time lockstep.
#   build/bin/tabv run config/graphs/hover.yaml --duration 10 [--realtime]
graph: hover
clock: sim
components:
  - name: sim
    library: tabv_sim_component
    params:
      start_hovering: true
      start_z_m: 1.0
      world_file: config/worlds/empty.yaml
      wait_control_command: true
      lockstep_timeout_s: 0.5            # only a dead controller takes this long; keeps runs repeatable on a loaded machine
  - name: mission
    library: tabv_trajectory_player
    params:
      trajectory_file: config/trajectories/hover_1m.yaml
      start_delay_s: 0.0
  - name: nmpc
    library: tabv_nmpc_component
  - name: indi
    library: tabv_indi_component
    params:
      lockstep_control_period_s: 0.005   # the NMPC answers each 200 Hz odometry sample
      lockstep_timeout_s: 0.5
# Split over two processes (or hosts): tabv run config/graphs/hover.yaml --only plant
#                                  and tabv run config/graphs/hover.yaml --only control
processes:
  - {name: plant, components: [sim, mission]}
  - {name: control, components: [nmpc, indi]}
