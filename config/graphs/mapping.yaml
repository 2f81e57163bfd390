# Mapping in the closed loop: the vehicle flies 1.5 m forward through the pillars world on a
# scripted trajectory (sim -> nmpc -> indi -> sim in sim-time lockstep), and the mapping component
# turns the simulator's depth cloud and odometry into the OctoMap on /occupancy (latched).
#   build/bin/tabv run config/graphs/mapping.yaml --duration 8
#   build/bin/tabv topic echo /mapping/status
graph: mapping
clock: sim
components:
  - name: sim
    library: tabv_sim_component
    params:
      start_hovering: true
      start_z_m: 1.0
      world_file: ../worlds/pillars.yaml
      wait_control_command: true
      # Each cloud's ack before the next step: clearing the open view of a cloud (no-return rays,
      # 15-20 ms) is slower than the sim's faster-than-real-time pace, and its input holds two.
      wait_mapping: true
      lockstep_timeout_s: 0.5
  - name: mission
    library: tabv_trajectory_player
    params:
      trajectory_file: ../../components/mapping/test/data/fly_forward.yaml
      start_delay_s: 0.0
  - name: nmpc
    library: tabv_nmpc_component
  - name: indi
    library: tabv_indi_component
    params:
      lockstep_control_period_s: 0.005   # the NMPC answers each 200 Hz odometry sample
      lockstep_timeout_s: 0.5
  - name: mapping
    library: tabv_mapping_component
    params:
      publish_rate_hz: 2.0
