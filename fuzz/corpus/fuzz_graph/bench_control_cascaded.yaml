# The paper's control benchmark loop with the previous (cascaded) controller (Sec. VI-B, Fig. 6):
#   sim -> (odom, imu) -> cascaded -> (rotor_thrust_cmd) -> sim, in sim-time lockstep.
# Driven by `tabv bench control --backend graph ...` like control_nmpc.yaml (see there).
graph: control_cascaded
clock: sim
components:
  - name: sim
    library: tabv_sim_component
    params:
      sim_file: sim_bench.yaml          # bench noise, no depth camera (bench_control replaces it)
      lockstep_timeout_s: 0.5           # long enough that a loaded machine cannot change the run
  - name: cascaded
    library: tabv_cascaded_component
