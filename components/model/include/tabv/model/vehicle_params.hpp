#pragma once
/// @file
/// Physical parameters of the terrestrial-aerial bimodal vehicle (TABV), paper Table I, plus the wheel
/// geometry and actuator limits the paper does not list (marked "assumed" below).
///
/// Frames: world W (z up, gravity along -z_W); body B at the centre of mass, x_B forward, y_B left along
/// the wheel axle, z_B along the rotor thrust. Rotors in PX4 quad-X order (index 0..3 = rotor 1..4):
///   rotor 1 front-right (+x, -y), rotor 2 rear-left (-x, +y), rotor 3 front-left (+x, +y),
///   rotor 4 rear-right (-x, -y); rotors 1 and 2 spin counter-clockwise seen from above, so their
///   reaction torque about z_B is negative (-c_m/c_t per newton of thrust), rotors 3 and 4 positive.
/// This is exactly the sign pattern of the allocation matrix of paper eq. 3.

#include <string>

#include <Eigen/Core>

namespace YAML {
class Node;
}  // namespace YAML

namespace tabv::model {

/// Vehicle parameters. In-class defaults are the paper's Table I (mass, inertia, arm, c_t, c_m) and
/// assumed values for what the paper does not give. The rotor coefficients are per rpm^2: hover needs
/// m g / 4 = 2.23 N per rotor, i.e. sqrt(2.23 / 1.7e-8) = 11.5 krpm.
struct VehicleParams {
  double mass_kg = 0.91;  ///< total mass m (Table I)
  /// Principal moments of inertia diag(Ixx, Iyy, Izz) in B (Table I: 7.7, 3.4, 7.3 g m^2).
  Eigen::Vector3d inertia_diag_kgm2 = Eigen::Vector3d(7.7e-3, 3.4e-3, 7.3e-3);
  double arm_length_m = 0.23;                 ///< centre-to-rotor distance L (Table I); lever arm is L / sqrt(2)
  double thrust_coeff_N_per_rpm2 = 1.7e-8;    ///< c_t: rotor thrust = c_t * rpm^2 (Table I)
  double torque_coeff_Nm_per_rpm2 = 3.7e-10;  ///< c_m: rotor drag torque = c_m * rpm^2 (Table I)
  double rotor_thrust_min_N = 0.0;            ///< lower rotor thrust limit (motors may stop)
  /// Upper rotor thrust limit (assumed): 2.3 x the per-rotor hover thrust, i.e. a thrust-to-weight
  /// ratio of 2.3 (5.13 N = 17.4 krpm with c_t above), typical of small racing-class quadrotors.
  double rotor_thrust_max_N = 5.13;
  double wheel_radius_m = 0.12;  ///< passive wheel radius (assumed; clears the rotors when pitched)
  double track_width_m = 0.56;   ///< distance between the two wheel contact points along y_B (assumed)
  /// Position of the wheel axle below the body origin along -z_B (0 = axle through the centre of
  /// mass, the paper's model). The unified model treats the contact height as contact_height_m()
  /// for every pitch, which is exact only for 0 (see dynamics.hpp).
  double axle_offset_z_m = 0.0;
  double gravity_mps2 = 9.81;                 ///< g (paper Sec. III-A)
  double motor_time_constant_up_s = 0.0125;   ///< first-order rotor lag when speeding up (simulator)
  double motor_time_constant_down_s = 0.025;  ///< first-order rotor lag when slowing down (simulator)
  double rolling_resistance_coeff = 0.02;     ///< F_d = C_rr F_n (simulator only; the model omits F_d)
  double wheel_friction_coeff = 0.8;          ///< Coulomb friction wheel/ground (simulator lateral limit)

  /// m g, the collective thrust that holds the vehicle in hover, N.
  double hover_thrust_N() const { return mass_kg * gravity_mps2; }
  /// Height of the body origin above flat ground when the vehicle stands level on its wheels:
  /// wheel_radius_m + axle_offset_z_m. Terrestrial mode keeps p_z at this value.
  double contact_height_m() const { return wheel_radius_m + axle_offset_z_m; }
  /// c_m / c_t, the yaw torque per newton of rotor thrust, m.
  double torque_to_thrust_ratio_m() const { return torque_coeff_Nm_per_rpm2 / thrust_coeff_N_per_rpm2; }
  /// Position of rotor i (0..3 = rotor 1..4) in B, m. The rotor plane contains the body origin.
  Eigen::Vector3d rotor_position_B(int i) const;
  /// Sign of the yaw reaction torque of rotor i (0..3): -1 for rotors 1, 2, +1 for rotors 3, 4.
  static double rotor_yaw_sign(int i);
  /// Rotor thrust for a rotor speed, N (thrust = c_t rpm^2).
  double rotor_thrust_from_speed_N(double speed_rpm) const;
  /// Rotor speed for a thrust, rpm; negative thrusts map to 0.
  double rotor_speed_from_thrust_rpm(double thrust_N) const;
  /// Inertia matrix diag(inertia_diag_kgm2).
  Eigen::Matrix3d inertia_kgm2() const { return inertia_diag_kgm2.asDiagonal(); }

  /// Lists every field once for the config loader (tabv/config/config.hpp): v(key, field, {unit,
  /// min, max, doc}). The ranges are what a vehicle of this kind can physically have.
  template <class V>
  void visit(V& v) {
    v("mass_kg", mass_kg, {"kg", 0.01, 1000.0, "total mass m (Table I)"});
    v("inertia_diag_kgm2", inertia_diag_kgm2, {"kg m^2", 1e-7, 100.0, "principal inertia diag(Ixx, Iyy, Izz) in B"});
    v("arm_length_m", arm_length_m, {"m", 0.01, 10.0, "centre-to-rotor distance L"});
    v("thrust_coeff_N_per_rpm2", thrust_coeff_N_per_rpm2, {"N/rpm^2", 1e-14, 1e-3, "c_t: thrust = c_t rpm^2"});
    v("torque_coeff_Nm_per_rpm2", torque_coeff_Nm_per_rpm2,
      {"N m/rpm^2", 1e-16, 1e-3, "c_m: rotor drag torque = c_m rpm^2"});
    v("rotor_thrust_min_N", rotor_thrust_min_N, {"N", 0.0, 1000.0, "lowest rotor thrust"});
    v("rotor_thrust_max_N", rotor_thrust_max_N, {"N", 0.0, 1000.0, "highest rotor thrust"});
    v("wheel_radius_m", wheel_radius_m, {"m", 0.005, 5.0, "passive wheel radius"});
    v("track_width_m", track_width_m, {"m", 0.01, 10.0, "distance between the wheel contacts along y_B"});
    v("axle_offset_z_m", axle_offset_z_m, {"m", 0.0, 5.0, "axle below the body origin along -z_B"});
    v("gravity_mps2", gravity_mps2, {"m/s^2", 0.1, 100.0, "gravity g"});
    v("motor_time_constant_up_s", motor_time_constant_up_s, {"s", 1e-5, 10.0, "rotor lag speeding up"});
    v("motor_time_constant_down_s", motor_time_constant_down_s, {"s", 1e-5, 10.0, "rotor lag slowing down"});
    v("rolling_resistance_coeff", rolling_resistance_coeff, {"", 0.0, 1.0, "C_rr: F_d = C_rr F_n (simulator)"});
    v("wheel_friction_coeff", wheel_friction_coeff, {"", 0.01, 10.0, "wheel/ground Coulomb friction (simulator)"});
  }
  /// Constraints between fields (rigid-body inertia, thrust range, lift and descent); writes
  /// "<field>: <reason>" and returns false when one fails. Part of IsValid().
  bool check_consistency(std::string* error) const;
  /// True if every field is in range and physically possible; otherwise writes "<field>: <reason>"
  /// to *error.
  bool IsValid(std::string* error) const;
};

/// Reads VehicleParams from a YAML mapping whose keys are the field names above (missing keys keep
/// their defaults), through the config loader: an unknown key, a value of the wrong type or an
/// impossible value throws tabv::Error "<source_name>:<line>: key '<key>' <reason>".
VehicleParams vehicle_params_from_yaml(const YAML::Node& node, const std::string& source_name);

/// Loads a YAML file (e.g. config/vehicle.yaml) with vehicle_params_from_yaml(); a missing or
/// unparsable file throws tabv::Error naming the file.
VehicleParams load_vehicle_params(const std::string& yaml_path);

}  // namespace tabv::model
