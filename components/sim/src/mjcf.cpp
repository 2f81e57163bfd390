#include "tabv/sim/mjcf.hpp"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <iomanip>
#include <locale>
#include <sstream>
#include <stdexcept>

namespace tabv::sim {
namespace {

// Inertia shift of a point mass at d (parallel-axis term): m (|d|^2 I - d d^T).
Eigen::Matrix3d parallel_axis(double mass, const Eigen::Vector3d& d) {
  return mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
}

std::string vec(const Eigen::Vector3d& v) {
  std::ostringstream os;
  os.imbue(std::locale::classic());
  os << std::setprecision(17) << v.x() << " " << v.y() << " " << v.z();
  return os.str();
}

}  // namespace

Eigen::Vector3d wheel_position_B(const model::VehicleParams& v, int side) {
  return Eigen::Vector3d(0.0, 0.5 * side * v.track_width_m, -v.axle_offset_z_m);
}

MassProperties wheel_mass_properties(const model::VehicleParams& v, const SimParams& s) {
  MassProperties w;
  w.mass_kg = s.wheel_mass_kg;
  const double r2 = v.wheel_radius_m * v.wheel_radius_m;
  // Uniform disc with its axis along y: 1/2 m r^2 about the axle, 1/4 m r^2 about a diameter.
  w.inertia_kgm2 = Eigen::Vector3d(0.25 * s.wheel_mass_kg * r2, 0.5 * s.wheel_mass_kg * r2, 0.25 * s.wheel_mass_kg * r2)
                       .asDiagonal();
  return w;
}

MassProperties base_mass_properties(const model::VehicleParams& v, const SimParams& s) {
  const double total_mass = s.mismatch.mass_scale * v.mass_kg;
  const Eigen::Vector3d com = s.mismatch.com_offset_B_m;
  const Eigen::Matrix3d total_inertia = s.mismatch.inertia_scale.cwiseProduct(v.inertia_diag_kgm2).asDiagonal();
  const MassProperties wheel = wheel_mass_properties(v, s);
  MassProperties base;
  base.mass_kg = total_mass - 2.0 * wheel.mass_kg;
  if (!(base.mass_kg > 0.0)) {
    throw std::invalid_argument("wheel_mass_kg: two wheels weigh more than the vehicle");
  }
  Eigen::Vector3d moment = total_mass * com;
  for (int side : {1, -1}) moment -= wheel.mass_kg * wheel_position_B(v, side);
  base.com_B_m = moment / base.mass_kg;
  base.inertia_kgm2 = total_inertia - parallel_axis(base.mass_kg, base.com_B_m - com);
  // The wheels spin freely about the axle (y_B), so their spin inertia is not part of the inertia
  // the rotors act on in flight, which is what VehicleParams gives: leave it out here.
  Eigen::Matrix3d wheel_without_spin = wheel.inertia_kgm2;
  wheel_without_spin(1, 1) = 0.0;
  for (int side : {1, -1}) {
    base.inertia_kgm2 -= wheel_without_spin + parallel_axis(wheel.mass_kg, wheel_position_B(v, side) - com);
  }
  const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(base.inertia_kgm2).eigenvalues();
  const double tol = 1e-12;
  if (ev.minCoeff() <= tol || ev[0] + ev[1] < ev[2] - tol) {
    std::ostringstream os;
    os << "wheel_mass_kg: the wheels (" << s.wheel_mass_kg << " kg each at y = +-" << 0.5 * v.track_width_m
       << " m) leave an impossible inertia for the rest of the vehicle "
       << "(principal moments " << ev.transpose() << " kg m^2); lower wheel_mass_kg";
    throw std::invalid_argument(os.str());
  }
  return base;
}

std::string build_mjcf(const model::VehicleParams& v, const SimParams& s, int box_proxies, int cylinder_proxies) {
  const MassProperties base = base_mass_properties(v, s);
  const MassProperties wheel = wheel_mass_properties(v, s);
  std::ostringstream x;
  x.imbue(std::locale::classic());
  x << std::setprecision(17);
  const Eigen::Matrix3d& I = base.inertia_kgm2;
  // Collision bits: vehicle geoms (contype 1, conaffinity 2) touch world geoms (contype 2,
  // conaffinity 1) and never each other.
  x << "<mujoco model=\"tabv\">\n"
    << "  <compiler angle=\"radian\"/>\n"
    << "  <option timestep=\"" << s.timestep_s << "\" integrator=\""
    << (s.integrator == Integrator::kRk4 ? "RK4" : "Euler") << "\" gravity=\"0 0 " << -v.gravity_mps2
    << "\" cone=\"elliptic\" impratio=\"10\"/>\n"
    << "  <size nconmax=\"200\" njmax=\"1000\"/>\n"
    << "  <default>\n"
    << "    <geom solref=\"" << s.contact_time_constant_s << " " << s.contact_damping_ratio << "\" condim=\"3\"/>\n"
    << "  </default>\n"
    << "  <worldbody>\n"
    << "    <geom name=\"ground\" type=\"plane\" size=\"0 0 1\" contype=\"2\" conaffinity=\"1\" "
    << "friction=\"" << v.wheel_friction_coeff << " 0 0\"/>\n";
  for (int i = 0; i < box_proxies; ++i) {
    x << "    <geom name=\"box_proxy_" << i << "\" type=\"box\" size=\"0.5 0.5 0.5\" pos=\"0 0 -100\" "
      << "contype=\"0\" conaffinity=\"0\" friction=\"" << s.body_friction_coeff << " 0 0\"/>\n";
  }
  for (int i = 0; i < cylinder_proxies; ++i) {
    x << "    <geom name=\"cylinder_proxy_" << i << "\" type=\"cylinder\" size=\"0.5 0.5\" "
      << "pos=\"0 0 -100\" contype=\"0\" conaffinity=\"0\" friction=\"" << s.body_friction_coeff << " 0 0\"/>\n";
  }
  x << "    <body name=\"base\" pos=\"0 0 " << v.contact_height_m() << "\">\n"
    << "      <freejoint name=\"root\"/>\n"
    << "      <inertial pos=\"" << vec(base.com_B_m) << "\" mass=\"" << base.mass_kg << "\" fullinertia=\"" << I(0, 0)
    << " " << I(1, 1) << " " << I(2, 2) << " " << I(0, 1) << " " << I(0, 2) << " " << I(1, 2) << "\"/>\n"
    << "      <geom name=\"frame\" type=\"box\" size=\"" << vec(s.frame_half_size_m)
    << "\" contype=\"1\" conaffinity=\"2\" friction=\"" << s.body_friction_coeff << " 0 0\"/>\n"
    << "      <site name=\"imu\" pos=\"" << vec(s.imu.position_B_m) << "\"/>\n";
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d r = v.rotor_position_B(i);
    x << "      <site name=\"rotor" << i + 1 << "\" pos=\"" << vec(r) << "\"/>\n"
      << "      <geom name=\"rotor" << i + 1 << "_disc\" type=\"cylinder\" size=\"" << s.rotor_radius_m
      << " 0.005\" pos=\"" << vec(r) << "\" contype=\"1\" conaffinity=\"2\" friction=\"" << s.body_friction_coeff
      << " 0 0\"/>\n";
  }
  for (int side : {1, -1}) {
    const char* name = side > 0 ? "wheel_left" : "wheel_right";
    const Eigen::Vector3d diag = wheel.inertia_kgm2.diagonal();
    x << "      <body name=\"" << name << "\" pos=\"" << vec(wheel_position_B(v, side)) << "\">\n"
      << "        <joint name=\"" << name << "_hinge\" type=\"hinge\" axis=\"0 1 0\"/>\n"
      << "        <inertial pos=\"0 0 0\" mass=\"" << wheel.mass_kg << "\" diaginertia=\"" << vec(diag) << "\"/>\n"
      << "        <geom name=\"" << name << "\" type=\"sphere\" size=\"" << v.wheel_radius_m
      << "\" contype=\"1\" conaffinity=\"2\" friction=\"" << v.wheel_friction_coeff << " 0 0\"/>\n"
      << "      </body>\n";
  }
  x << "    </body>\n"
    << "  </worldbody>\n"
    << "  <actuator>\n";
  const double kappa = v.torque_to_thrust_ratio_m();
  for (int i = 0; i < 4; ++i) {
    x << "    <motor name=\"rotor" << i + 1 << "\" site=\"rotor" << i + 1 << "\" gear=\"0 0 1 0 0 "
      << model::VehicleParams::rotor_yaw_sign(i) * kappa << "\"/>\n";
  }
  x << "  </actuator>\n"
    << "  <sensor>\n"
    << "    <gyro name=\"gyro\" site=\"imu\"/>\n"
    << "    <accelerometer name=\"accel\" site=\"imu\"/>\n"
    << "  </sensor>\n"
    << "</mujoco>\n";
  return x.str();
}

}  // namespace tabv::sim
