# Vehicle parameters of the terrestrial-aerial bimodal vehicle (TABV), read by
# tabv::model::load_vehicle_params() (components/model). Keys are the fields of
# tabv::model::VehicleParams; an unknown key, a wrong type or an impossible value is an error
# naming this file, the line and the key. SI units; the unit is in each name.
# Values marked "Table I" are from the paper (Zhang et al., IROS 2023); "assumed" are not in the paper.

mass_kg: 0.91                        # total mass m (Table I)
inertia_diag_kgm2: [7.7e-3, 3.4e-3, 7.3e-3]  # diag(Ixx, Iyy, Izz) in the body frame (Table I, g m^2 there)
arm_length_m: 0.23                   # centre-to-rotor distance L; lever arm L/sqrt(2) (Table I)
thrust_coeff_N_per_rpm2: 1.7e-8      # c_t: rotor thrust = c_t rpm^2 (Table I); hover = 11.5 krpm
torque_coeff_Nm_per_rpm2: 3.7e-10    # c_m: rotor drag torque = c_m rpm^2 (Table I)
rotor_thrust_min_N: 0.0              # lowest rotor thrust (motors may stop)
rotor_thrust_max_N: 5.13             # highest rotor thrust: 2.3 x hover per rotor, thrust/weight 2.3 (assumed)
wheel_radius_m: 0.12                 # passive wheel radius (assumed)
track_width_m: 0.56                  # distance between the two wheel contacts along y_B (assumed)
axle_offset_z_m: 0.0                 # axle below the body origin along -z_B; 0 = through the CoM (paper model)
gravity_mps2: 9.81                   # g
motor_time_constant_up_s: 0.0125     # first-order rotor lag, speeding up (simulator; RotorS value)
motor_time_constant_down_s: 0.025    # first-order rotor lag, slowing down (simulator; RotorS value)
rolling_resistance_coeff: 0.02       # F_d = C_rr F_n, simulator only (the model omits F_d like the paper)
wheel_friction_coeff: 0.8            # wheel/ground Coulomb friction, limits the lateral force (simulator)
