# The simulator alone, free running (no controller: rotors hold their last command, here off).
#   build/bin/tabv run config/graphs/sim_only.yaml --duration 5
#   build/bin/tabv topic echo /odom --once
graph: sim_only
clock: sim
components:
  - name: sim
    library: tabv_sim_component
    params:
      vehicle_file: config/vehicle.yaml
      world_file: config/worlds/pillars.yaml
      lockstep: false
