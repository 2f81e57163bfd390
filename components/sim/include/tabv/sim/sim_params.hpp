#pragma once
/// Parameters of the plant simulator that are not vehicle parameters (those are
/// tabv::model::VehicleParams and are never duplicated here). Defaults follow
/// design/notes/control-anchors.md §4: 1 ms fixed step, ADIS16448-like IMU at 1 kHz, a D430-like
/// depth camera (87° x 58°, 160 x 120, 0.2-8 m, 15 Hz), odometry at 200 Hz.
#include <Eigen/Core>

#include <optional>
#include <string>
#include <utility>

namespace YAML {
class Node;
}  // namespace YAML
namespace tabv::config {
template <class E>
struct EnumNames;
}  // namespace tabv::config

namespace tabv::sim {

/// Differences between the true plant and the nominal VehicleParams the controllers use
/// (disturbance "model mismatch").
struct PlantMismatch {
  /// True total mass = mass_scale * VehicleParams::mass_kg.
  double mass_scale = 1.0;
  /// True principal inertia = inertia_scale (component-wise) * VehicleParams::inertia_diag_kgm2.
  Eigen::Vector3d inertia_scale = Eigen::Vector3d::Ones();
  /// True centre of mass in B (B's origin stays the nominal centre of mass), m.
  Eigen::Vector3d com_offset_B_m = Eigen::Vector3d::Zero();

  template <class V>
  void visit(V& v) {
    v("mass_scale", mass_scale, {"", 0.01, 100.0, "true mass / nominal mass"});
    v("inertia_scale", inertia_scale, {"", 0.01, 100.0, "true inertia / nominal, per axis"});
    v("com_offset_B_m", com_offset_B_m, {"m", -1.0, 1.0, "true centre of mass in B"});
  }
};

/// IMU noise model: white noise plus a bias random walk per axis and a random turn-on bias
/// (RotorS gazebo_imu_plugin conventions; defaults are its ADIS16448 values).
struct ImuParams {
  bool enabled = true;
  double rate_hz = 1000.0;
  double gyro_noise_density_radps_per_sqrt_hz = 3.394e-4;
  double gyro_bias_random_walk_radps2_per_sqrt_hz = 3.8785e-5;
  double gyro_turn_on_bias_sigma_radps = 8.7e-3;
  double accel_noise_density_mps2_per_sqrt_hz = 4.0e-3;
  double accel_bias_random_walk_mps3_per_sqrt_hz = 6.0e-3;
  double accel_turn_on_bias_sigma_mps2 = 0.196;
  /// IMU position in B (the accelerometer then also measures rotational acceleration terms).
  Eigen::Vector3d position_B_m = Eigen::Vector3d::Zero();

  template <class V>
  void visit(V& v) {
    v("enabled", enabled, {"", {}, {}, "publish the IMU"});
    v("rate_hz", rate_hz, {"Hz", 0.01, 1e6, "sample rate (at most 1 / timestep_s)"});
    v("gyro_noise_density_radps_per_sqrt_hz", gyro_noise_density_radps_per_sqrt_hz,
      {"rad/s/sqrt(Hz)", 0.0, 1e3, "gyro white noise density"});
    v("gyro_bias_random_walk_radps2_per_sqrt_hz", gyro_bias_random_walk_radps2_per_sqrt_hz,
      {"rad/s^2/sqrt(Hz)", 0.0, 1e3, "gyro bias random walk"});
    v("gyro_turn_on_bias_sigma_radps", gyro_turn_on_bias_sigma_radps, {"rad/s", 0.0, 1e3, "gyro turn-on bias sigma"});
    v("accel_noise_density_mps2_per_sqrt_hz", accel_noise_density_mps2_per_sqrt_hz,
      {"m/s^2/sqrt(Hz)", 0.0, 1e3, "accelerometer white noise density"});
    v("accel_bias_random_walk_mps3_per_sqrt_hz", accel_bias_random_walk_mps3_per_sqrt_hz,
      {"m/s^3/sqrt(Hz)", 0.0, 1e3, "accelerometer bias random walk"});
    v("accel_turn_on_bias_sigma_mps2", accel_turn_on_bias_sigma_mps2,
      {"m/s^2", 0.0, 1e3, "accelerometer turn-on bias sigma"});
    v("position_B_m", position_B_m, {"m", -10.0, 10.0, "IMU position in B"});
  }
};

/// Odometry: the true body pose and velocity with optional white noise.
struct OdometryParams {
  bool enabled = true;
  double rate_hz = 200.0;
  double position_noise_sigma_m = 0.0;
  double velocity_noise_sigma_mps = 0.0;
  double attitude_noise_sigma_rad = 0.0;  ///< per axis, as a small rotation applied in B
  double angular_velocity_noise_sigma_radps = 0.0;

  template <class V>
  void visit(V& v) {
    v("enabled", enabled, {"", {}, {}, "publish odometry"});
    v("rate_hz", rate_hz, {"Hz", 0.01, 1e6, "rate (at most 1 / timestep_s)"});
    v("position_noise_sigma_m", position_noise_sigma_m, {"m", 0.0, 1e3, "position white noise sigma"});
    v("velocity_noise_sigma_mps", velocity_noise_sigma_mps, {"m/s", 0.0, 1e3, "velocity white noise sigma"});
    v("attitude_noise_sigma_rad", attitude_noise_sigma_rad, {"rad", 0.0, 1e3, "attitude noise sigma per axis"});
    v("angular_velocity_noise_sigma_radps", angular_velocity_noise_sigma_radps,
      {"rad/s", 0.0, 1e3, "angular velocity white noise sigma"});
  }
};

/// Measured rotor speeds (ESC telemetry / encoders) with white noise.
struct RotorSpeedParams {
  bool enabled = true;
  double rate_hz = 1000.0;
  double noise_sigma_rpm = 20.0;

  template <class V>
  void visit(V& v) {
    v("enabled", enabled, {"", {}, {}, "publish rotor speeds"});
    v("rate_hz", rate_hz, {"Hz", 0.01, 1e6, "rate (at most 1 / timestep_s)"});
    v("noise_sigma_rpm", noise_sigma_rpm, {"rpm", 0.0, 1e5, "white noise sigma"});
  }
};

/// Depth camera by ray casting against the World (pinhole, one ray per pixel).
struct DepthCameraParams {
  bool enabled = true;
  double rate_hz = 15.0;
  int width_px = 160;
  int height_px = 120;
  double horizontal_fov_rad = 1.5184364492350666;  ///< 87 deg (RealSense D430)
  double vertical_fov_rad = 1.0122909661567112;    ///< 58 deg
  /// Limits of the depth along the optical axis, like a stereo camera. A pixel whose ray meets
  /// nothing within max_depth_m is +Inf (no return: free that far); one that meets something
  /// nearer than min_depth_m is NaN (no measurement). See DepthFrame.
  double min_depth_m = 0.2;
  double max_depth_m = 8.0;
  /// Stereo-like depth noise: sigma = range_noise_coeff_per_m * depth^2 (0 = exact).
  double depth_noise_coeff_per_m = 0.0;
  /// Camera position in B and its downward tilt about y_B (0 = optical axis along x_B).
  Eigen::Vector3d position_B_m = Eigen::Vector3d(0.1, 0.0, 0.0);
  double tilt_down_rad = 0.0;
  /// Points in the world frame (true) or in the camera optical frame (z forward, x right, y down).
  bool points_in_world_frame = true;
  /// Whether rays hit the ground plane (a real camera sees the floor).
  bool see_ground = true;

  template <class V>
  void visit(V& v) {
    v("enabled", enabled, {"", {}, {}, "publish depth clouds"});
    v("rate_hz", rate_hz, {"Hz", 0.01, 1e6, "frame rate (at most 1 / timestep_s)"});
    v("width_px", width_px, {"px", 1, 4096, "image width"});
    v("height_px", height_px, {"px", 1, 4096, "image height"});
    v("horizontal_fov_rad", horizontal_fov_rad, {"rad", 1e-3, 3.1, "horizontal field of view"});
    v("vertical_fov_rad", vertical_fov_rad, {"rad", 1e-3, 3.1, "vertical field of view"});
    v("min_depth_m", min_depth_m, {"m", 0.0, 1000.0, "nearest depth along the optical axis (nearer: NaN)"});
    v("max_depth_m", max_depth_m, {"m", 0.01, 1000.0, "farthest depth (> min_depth_m; nothing within: +Inf)"});
    v("depth_noise_coeff_per_m", depth_noise_coeff_per_m, {"1/m", 0.0, 10.0, "sigma = coeff * depth^2"});
    v("position_B_m", position_B_m, {"m", -10.0, 10.0, "camera position in B"});
    v("tilt_down_rad", tilt_down_rad, {"rad", -1.6, 1.6, "downward tilt about y_B"});
    v("points_in_world_frame", points_in_world_frame, {"", {}, {}, "points in W (true) or the optical frame"});
    v("see_ground", see_ground, {"", {}, {}, "rays hit the ground plane"});
  }
};

/// Which plant the simulator steps. kIdeal: the nominal vehicle (apart from `mismatch`), no
/// aerodynamics beyond thrust, no latency, no vibration. kRealistic: in addition every effect of
/// RealisticPlantParams that is enabled, with the parameter errors drawn from the simulator's seed
/// when it is constructed (draw_true_plant(), plant_effects.hpp).
enum class PlantProfile { kIdeal, kRealistic };

/// Parameter errors of the realistic plant, drawn once per run from the seed (stream of its own,
/// so that they do not depend on which sensors draw noise). Drawn in the same order whatever is
/// enabled, so a run with one range set to 0 has the same other errors.
struct ParameterErrorParams {
  bool enabled = true;
  /// Rotor i's true thrust is (1 + e_i) c_t rpm^2 with e_i ~ U[-max, max], independently per rotor.
  /// Its reaction torque scales with it ((1 + e_i) c_m rpm^2: the ratio c_m / c_t of each rotor
  /// stays nominal), and the measured rotor speeds are the true ones.
  double rotor_thrust_error_max = 0.05;
  /// True mass = (1 + mass_error) * nominal (a fixed error: the vehicle is heavier than modelled).
  double mass_error = 0.05;
  /// True principal inertia per axis = (1 + e) * nominal with e ~ U[-max, max] per axis.
  double inertia_error_max = 0.10;
  /// The true centre of mass lies |d| ~ U[min, max] from the axle (the y_B axis through B's origin),
  /// in a direction in the x-z plane of B at an angle ~ U[0, 2 pi) (d_y = 0: along the axle is not
  /// "off the axle"). The model's axle_offset_z_m stays 0.
  double com_offset_min_m = 0.01;
  double com_offset_max_m = 0.02;

  template <class V>
  void visit(V& v) {
    v("enabled", enabled, {"", {}, {}, "draw the parameter errors"});
    v("rotor_thrust_error_max", rotor_thrust_error_max,
      {"", 0.0, 0.5, "per-rotor thrust (and torque) coefficient error, uniform in +-max"});
    v("mass_error", mass_error, {"", -0.5, 1.0, "true mass / nominal - 1 (fixed)"});
    v("inertia_error_max", inertia_error_max, {"", 0.0, 0.5, "per-axis inertia error, uniform in +-max"});
    v("com_offset_min_m", com_offset_min_m, {"m", 0.0, 0.1, "least distance of the centre of mass from the axle"});
    v("com_offset_max_m", com_offset_max_m, {"m", 0.0, 0.1, "greatest distance (>= com_offset_min_m)"});
  }
  bool check_consistency(std::string* error) const;
};

/// Rotor drag (Faessler, Franchi, Scaramuzza, RA-L 2018, eq. 1-2: F = -R D R^T v with
/// D = diag(d_x, d_y, 0)), applied per rotor at its hub: rotor i feels
///   F_i^B = -(rpm_i / rpm_hover) * 1/4 * diag(d_x, d_y, 0) * v_air_i^B,
/// v_air_i the air-relative velocity of its hub (body velocity, rotation included, minus the wind)
/// in B, and rpm_hover the nominal hover speed. Drag grows with rotor speed (blade flapping and
/// induced drag are proportional to it), so the sum is Faessler's -R D R^T v at hover speed and
/// translation. Applied at the hubs, it also gives a torque about the (offset) centre of mass and
/// a yaw damping when the vehicle turns.
struct RotorDragParams {
  bool enabled = true;
  /// d_x, d_y of the whole vehicle at hover speed, kg/s: the mass-normalised 0.544 and 0.386 1/s
  /// that Faessler et al. identified for their vehicle, times the nominal mass 0.91 kg (see the
  /// sim README on where these figures come from).
  Eigen::Vector2d coeff_kg_per_s = Eigen::Vector2d(0.495, 0.351);

  template <class V>
  void visit(V& v) {
    v("enabled", enabled, {"", {}, {}, "rotor drag"});
    v("coeff_kg_per_s", coeff_kg_per_s, {"kg/s", 0.0, 10.0, "d_x, d_y of the whole vehicle at hover rotor speed"});
  }
};

/// Ground effect (Cheeseman and Bennett 1955): rotor i's thrust at a given speed is multiplied by
///   T_IGE / T_OGE = 1 / (1 - (R / (4 z_i))^2),
/// z_i the height of its hub above the ground plane, R = SimParams::rotor_radius_m; the ratio is
/// capped at max_thrust_ratio (the formula diverges at z = R / 4; the cap is reached at
/// z = R / (4 sqrt(1 - 1 / max_thrust_ratio))). The reaction torque is not changed.
struct GroundEffectParams {
  bool enabled = true;
  double max_thrust_ratio = 1.25;

  template <class V>
  void visit(V& v) {
    v("enabled", enabled, {"", {}, {}, "ground effect"});
    v("max_thrust_ratio", max_thrust_ratio, {"", 1.0, 5.0, "cap on T_IGE / T_OGE near the ground"});
  }
};

/// Transport delays, each a whole number of physics steps.
struct LatencyParams {
  bool enabled = true;
  /// Odometry (motion capture transport): the sample of the state at t is delivered at t + this,
  /// stamped t (the capture time).
  double odometry_s = 0.010;
  /// Rotor commands: a command set before the step from t takes effect at t + this.
  double rotor_command_s = 0.005;

  template <class V>
  void visit(V& v) {
    v("enabled", enabled, {"", {}, {}, "latencies"});
    v("odometry_s", odometry_s, {"s", 0.0, 1.0, "odometry delivered this long after its stamp (whole steps)"});
    v("rotor_command_s", rotor_command_s, {"s", 0.0, 1.0, "a rotor command takes effect this long after it arrives"});
  }
};

/// IMU vibration: white noise added to every IMU sample on top of ImuParams' noise, per axis with
///   sigma = sigma_at_hover * (mean rotor speed / nominal hover speed)^2
/// (vibration forces grow with the square of the rotor speed: rotor imbalance).
struct VibrationParams {
  bool enabled = true;
  double accel_sigma_at_hover_mps2 = 0.5;
  double gyro_sigma_at_hover_radps = 0.03;

  template <class V>
  void visit(V& v) {
    v("enabled", enabled, {"", {}, {}, "IMU vibration noise"});
    v("accel_sigma_at_hover_mps2", accel_sigma_at_hover_mps2,
      {"m/s^2", 0.0, 100.0, "accelerometer vibration sigma per sample at hover rotor speed"});
    v("gyro_sigma_at_hover_radps", gyro_sigma_at_hover_radps,
      {"rad/s", 0.0, 10.0, "gyro vibration sigma per sample at hover rotor speed"});
  }
};

/// Wind: steady plus gusts, each axis of the gust a first-order Gauss-Markov process (the
/// first-order form of the Dryden model) with stationary sigma and correlation time tau:
///   g_{k+1} = a g_k + sigma sqrt(1 - a^2) n_k,  a = exp(-dt / tau),  g_0 ~ N(0, sigma^2).
/// It enters the rotor drag (air-relative velocity) and the body drag.
struct WindParams {
  bool enabled = false;
  Eigen::Vector3d steady_W_mps = Eigen::Vector3d(1.0, 0.0, 0.0);
  Eigen::Vector3d gust_sigma_mps = Eigen::Vector3d(0.5, 0.5, 0.25);
  double gust_time_constant_s = 2.0;

  template <class V>
  void visit(V& v) {
    v("enabled", enabled, {"", {}, {}, "wind (off by default: mocap flights are indoors)"});
    v("steady_W_mps", steady_W_mps, {"m/s", -50.0, 50.0, "steady wind in W"});
    v("gust_sigma_mps", gust_sigma_mps, {"m/s", 0.0, 20.0, "gust standard deviation per axis of W"});
    v("gust_time_constant_s", gust_time_constant_s, {"s", 1e-3, 1e4, "gust correlation time"});
  }
};

/// Quadratic drag of the body on the air-relative velocity of the body origin,
/// F = -coeff |v_air| v_air (coeff = rho C_d A / 2), at the true centre of mass. 0 by default: at the
/// speeds of the benchmarks the linear drag that Faessler et al. identified (RotorDragParams)
/// already lumps the body's drag.
struct BodyDragParams {
  double coeff_kg_per_m = 0.0;

  template <class V>
  void visit(V& v) {
    v("coeff_kg_per_m", coeff_kg_per_m, {"kg/m", 0.0, 10.0, "rho C_d A / 2 of the body"});
  }
};

/// The effects of the realistic plant (read only with SimParams::plant = kRealistic). Each can be
/// switched off on its own (`enabled`) to see what it costs.
struct RealisticPlantParams {
  ParameterErrorParams parameter_errors;
  RotorDragParams rotor_drag;
  GroundEffectParams ground_effect;
  LatencyParams latency;
  VibrationParams vibration;
  WindParams wind;
  BodyDragParams body_drag;

  template <class V>
  void visit(V& v) {
    v("parameter_errors", parameter_errors, {"", {}, {}, "seeded thrust, mass, inertia, centre-of-mass errors"});
    v("rotor_drag", rotor_drag, {"", {}, {}, "rotor drag (Faessler et al. 2018)"});
    v("ground_effect", ground_effect, {"", {}, {}, "ground effect (Cheeseman-Bennett)"});
    v("latency", latency, {"", {}, {}, "odometry and rotor command latency"});
    v("vibration", vibration, {"", {}, {}, "IMU noise growing with rotor speed"});
    v("wind", wind, {"", {}, {}, "steady wind and gusts"});
    v("body_drag", body_drag, {"", {}, {}, "quadratic body drag"});
  }
};

/// kLeapfrog: MuJoCo's semi-implicit Euler step with the velocities staggered by half a step
/// (Stormer-Verlet / leapfrog): second order in position, one dynamics evaluation per step (free
/// fall exact). The reported velocities are brought back to the sample times.
/// kEuler: MuJoCo's semi-implicit Euler as is (first order; free fall 4.9 mm off after 1 s at 1 ms).
/// kRk4: MuJoCo's RK4 (fourth order in free flight, ~5x the cost per step).
enum class Integrator { kLeapfrog, kEuler, kRk4 };

struct SimParams {
  /// Fixed physics step; must be a whole number of nanoseconds, <= 1 ms.
  double timestep_s = 0.001;
  Integrator integrator = Integrator::kLeapfrog;

  /// Soft-contact time constant and damping ratio (MuJoCo solref); >= 2 timesteps.
  double contact_time_constant_s = 0.004;
  double contact_damping_ratio = 1.0;
  /// Friction of the vehicle body and of obstacles (wheel/ground friction is
  /// VehicleParams::wheel_friction_coeff).
  double body_friction_coeff = 0.5;
  /// Rolling resistance C_rr F_n tanh(v / v_eps) is smoothed below this wheel rim speed.
  double rolling_speed_epsilon_mps = 0.01;

  /// Mass of one wheel (part of VehicleParams::mass_kg, not added to it); spin inertia of a disc.
  double wheel_mass_kg = 0.02;
  /// Rotor (propeller) radius: rotors collide as thin discs of this radius.
  double rotor_radius_m = 0.0635;
  /// Half extents of the central frame box that collides.
  Eigen::Vector3d frame_half_size_m = Eigen::Vector3d(0.07, 0.05, 0.025);

  /// Obstacles within this xy distance of the vehicle are live in MuJoCo (the others cannot be
  /// reached before the set is refreshed); must exceed the vehicle radius by a margin.
  double obstacle_proxy_radius_m = 2.0;
  /// Wheel normal force above which a wheel counts as on the ground.
  double ground_contact_force_threshold_N = 0.05;

  PlantMismatch mismatch;
  /// kIdeal by default; kRealistic adds `realistic` (resolved by the Simulator from its seed).
  PlantProfile plant = PlantProfile::kIdeal;
  RealisticPlantParams realistic;
  ImuParams imu;
  OdometryParams odometry;
  RotorSpeedParams rotor_speed;
  DepthCameraParams depth;

  /// Lists every field once for the config loader (tabv/config/config.hpp) and `tabv params`.
  template <class V>
  void visit(V& v) {
    v("timestep_s", timestep_s, {"s", 1e-6, 1e-3, "fixed physics step (whole nanoseconds)"});
    v("integrator", integrator, {"", {}, {}, "MuJoCo integrator"});
    v("contact_time_constant_s", contact_time_constant_s, {"s", 1e-6, 1.0, "soft-contact time constant (solref)"});
    v("contact_damping_ratio", contact_damping_ratio, {"", 1e-3, 100.0, "soft-contact damping ratio"});
    v("body_friction_coeff", body_friction_coeff, {"", 0.0, 10.0, "friction of body and obstacles"});
    v("rolling_speed_epsilon_mps", rolling_speed_epsilon_mps,
      {"m/s", 1e-6, 10.0, "rim speed below which rolling resistance is smoothed"});
    v("wheel_mass_kg", wheel_mass_kg, {"kg", 1e-4, 10.0, "mass of one wheel (part of mass_kg)"});
    v("rotor_radius_m", rotor_radius_m, {"m", 1e-3, 1.0, "propeller radius (collision disc)"});
    v("frame_half_size_m", frame_half_size_m, {"m", 1e-3, 10.0, "half extents of the frame box"});
    v("obstacle_proxy_radius_m", obstacle_proxy_radius_m,
      {"m", 0.1, 1000.0, "obstacles within this xy distance are live in MuJoCo"});
    v("ground_contact_force_threshold_N", ground_contact_force_threshold_N,
      {"N", 0.0, 1000.0, "wheel normal force that counts as ground contact"});
    v("mismatch", mismatch, {"", {}, {}, "true plant vs nominal vehicle"});
    v("plant", plant, {"", {}, {}, "plant profile: ideal or realistic (adds `realistic`)"});
    v("realistic", realistic, {"", {}, {}, "effects of the realistic plant"});
    v("imu", imu, {"", {}, {}, "IMU"});
    v("odometry", odometry, {"", {}, {}, "odometry"});
    v("rotor_speed", rotor_speed, {"", {}, {}, "measured rotor speeds"});
    v("depth", depth, {"", {}, {}, "depth camera"});
  }
  /// Constraints between fields (whole-nanosecond step, contact time constant, sensor rates at
  /// most 1 / timestep_s, depth range, latencies in whole steps); writes "<field>: <reason>" and returns false when one
  /// fails.
  bool check_consistency(std::string* error) const;
  /// True if every field is valid; otherwise writes "<field>: <reason>" to *error.
  bool IsValid(std::string* error) const;

  /// The latencies in force: realistic.latency's with the realistic plant and latency enabled, else 0.
  double odometry_latency_s() const { return latency_in_force() ? realistic.latency.odometry_s : 0.0; }
  double rotor_command_latency_s() const { return latency_in_force() ? realistic.latency.rotor_command_s : 0.0; }

 private:
  bool latency_in_force() const { return plant == PlantProfile::kRealistic && realistic.latency.enabled; }
};

const char* to_string(Integrator integrator);
const char* to_string(PlantProfile plant);
/// The plant profile named `name` ("ideal" or "realistic"); std::nullopt for any other name.
std::optional<PlantProfile> plant_from_name(const std::string& name);

/// Reads SimParams from a YAML mapping with the field names above as keys (nested maps for
/// mismatch, realistic, imu, odometry, rotor_speed, depth; integrator "leapfrog", "euler" or "rk4";
/// plant "ideal" or "realistic") through
/// the config loader; missing keys keep their defaults. Strict: unknown keys, wrong types or invalid
/// values throw tabv::Error "<source_name>:<line>: key '<key>' <reason>".
SimParams sim_params_from_yaml(const YAML::Node& node, const std::string& source_name);
/// The same from a file.
SimParams load_sim_params(const std::string& path);

}  // namespace tabv::sim

template <>
struct tabv::config::EnumNames<tabv::sim::Integrator> {
  static constexpr std::pair<tabv::sim::Integrator, const char*> kValues[] = {
      {tabv::sim::Integrator::kLeapfrog, "leapfrog"},
      {tabv::sim::Integrator::kEuler, "euler"},
      {tabv::sim::Integrator::kRk4, "rk4"}};
};
template <>
struct tabv::config::EnumNames<tabv::sim::PlantProfile> {
  static constexpr std::pair<tabv::sim::PlantProfile, const char*> kValues[] = {
      {tabv::sim::PlantProfile::kIdeal, "ideal"}, {tabv::sim::PlantProfile::kRealistic, "realistic"}};
};
