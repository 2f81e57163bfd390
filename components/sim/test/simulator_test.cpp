// The Simulator as the component sees it: command validation, collisions, determinism, the sensor
// schedule and the noise statistics of odometry and rotor speeds.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <thread>
#include <vector>

#include "tabv/sim/mjcf.hpp"
#include "tabv/sim/simulator.hpp"
#include "tabv/sim/world_file.hpp"
#include "test_util.hpp"

namespace tabv::sim {
namespace {

using test::AttitudeHold;
using test::quiet_params;

TEST(Simulator, RejectsNonFiniteCommandsAndClampsOutOfRange) {
  const model::VehicleParams v;
  Simulator sim(v, quiet_params(), World(), 1, InitialState::hovering(v, {0, 0, 1}, 0.0));
  const std::array<double, 4> good{2.0, 2.1, 2.2, 2.3};
  EXPECT_EQ(sim.set_rotor_thrust_command(good).status, CommandStatus::kAccepted);
  for (double bad : {std::nan(""), std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()}) {
    const CommandResult r = sim.set_rotor_thrust_command({1.0, 1.0, bad, 1.0});
    EXPECT_EQ(r.status, CommandStatus::kRejected);
    EXPECT_NE(std::strstr(r.c_str(), "rotor 3"), nullptr) << r.c_str();
    EXPECT_EQ(sim.true_state().rotor_thrust_command_N, good);  // previous command kept
  }
  CommandResult r = sim.set_rotor_thrust_command({-1.0, 2.0, 2.0, 2.0});
  EXPECT_EQ(r.status, CommandStatus::kClamped);
  EXPECT_NE(std::strstr(r.c_str(), "rotor 1"), nullptr) << r.c_str();
  EXPECT_EQ(sim.true_state().rotor_thrust_command_N[0], v.rotor_thrust_min_N);
  r = sim.set_rotor_thrust_command({2.0, 2.0, 2.0, 1e6});
  EXPECT_EQ(r.status, CommandStatus::kClamped);
  EXPECT_NE(std::strstr(r.c_str(), "maximum"), nullptr) << r.c_str();
  EXPECT_EQ(sim.true_state().rotor_thrust_command_N[3], v.rotor_thrust_max_N);
  for (int k = 0; k < 200; ++k) sim.step();
  for (double t : sim.true_state().rotor_thrust_N) {
    EXPECT_TRUE(std::isfinite(t));
    EXPECT_LE(t, v.rotor_thrust_max_N + 1e-12);
    EXPECT_GE(t, v.rotor_thrust_min_N);
  }
  EXPECT_EQ(sim.physics_status().commands_rejected, 3);
  EXPECT_EQ(sim.physics_status().commands_clamped, 2);
  EXPECT_TRUE(sim.physics_status().ok);
  EXPECT_TRUE(sim.true_state().p_W.allFinite());
}

TEST(Simulator, ConstructorNamesInvalidParameters) {
  const model::VehicleParams v;
  SimParams p;
  p.depth.width_px = 0;
  try {
    Simulator sim(v, p, World(), 1, InitialState::on_ground(v, 0, 0, 0));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("depth.width_px"), std::string::npos) << e.what();
  }
  model::VehicleParams bad = v;
  bad.mass_kg = -1.0;
  EXPECT_THROW(Simulator(bad, SimParams(), World(), 1, InitialState::on_ground(v, 0, 0, 0)), std::invalid_argument);
  p = SimParams();
  p.wheel_mass_kg = 0.3;  // too heavy for the given inertia
  try {
    Simulator sim(v, p, World(), 1, InitialState::on_ground(v, 0, 0, 0));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("wheel_mass_kg"), std::string::npos) << e.what();
  }
  InitialState init = InitialState::on_ground(v, 0, 0, 0);
  init.rotor_thrust_N[2] = std::nan("");
  EXPECT_THROW(Simulator(v, SimParams(), World(), 1, init), std::invalid_argument);
}

TEST(Simulator, ModelMassPropertiesAddUpToTheVehicle) {
  // Independent of MuJoCo: base + two wheels reproduce mass, CoM and inertia about the CoM.
  const model::VehicleParams v;
  SimParams p;
  p.mismatch.com_offset_B_m = Eigen::Vector3d(0.01, -0.005, 0.002);
  const MassProperties base = base_mass_properties(v, p);
  const MassProperties wheel = wheel_mass_properties(v, p);
  const double m = base.mass_kg + 2.0 * wheel.mass_kg;
  EXPECT_NEAR(m, v.mass_kg, 1e-12);
  Eigen::Vector3d com = base.mass_kg * base.com_B_m;
  for (int s : {1, -1}) com += wheel.mass_kg * wheel_position_B(v, s);
  com /= m;
  EXPECT_LT((com - p.mismatch.com_offset_B_m).norm(), 1e-12);
  auto shift = [](double mass, const Eigen::Vector3d& d) {
    return Eigen::Matrix3d(mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose()));
  };
  // VehicleParams' inertia is what the rotors see in flight, where the passive wheels spin freely
  // about the axle: the rigid sum without the wheels' spin inertia.
  Eigen::Matrix3d I = base.inertia_kgm2 + shift(base.mass_kg, base.com_B_m - com);
  for (int s : {1, -1}) {
    Eigen::Matrix3d wheel_no_spin = wheel.inertia_kgm2;
    wheel_no_spin(1, 1) = 0.0;
    I += wheel_no_spin + shift(wheel.mass_kg, wheel_position_B(v, s) - com);
  }
  EXPECT_LT((I - Eigen::Matrix3d(v.inertia_diag_kgm2.asDiagonal())).norm(), 1e-12);
  EXPECT_NEAR(wheel.inertia_kgm2(1, 1), 0.5 * p.wheel_mass_kg * v.wheel_radius_m * v.wheel_radius_m, 1e-15);
}

// Drives forward on the ground at ~1 m/s (pitch held, speed loop) until t_end.
void drive(Simulator* sim, double speed, double t_end) {
  const AttitudeHold hold(sim->vehicle());
  const double thrust = 0.5 * sim->vehicle().hover_thrust_N();
  while (sim->time_s() < t_end) {
    const double v = test::velocity_B(sim->true_state()).x();
    sim->set_rotor_thrust_command(hold.command(sim->true_state(), thrust, 0.03 + 0.3 * (speed - v), 0.0));
    sim->step();
  }
}

TEST(Simulator, DriveIntoAPillarIsReportedAsACollision) {
  const model::VehicleParams v;
  WorldInfo info;
  // Obstacle 0 far to the side, obstacle 1 in the path 5 m ahead (beyond the first proxy set).
  const World world(info, {Obstacle::cylinder({0.0, 6.0}, 0.3, 2.0), Obstacle::cylinder({5.0, 0.0}, 0.3, 2.0)});
  InitialState init = InitialState::on_ground(v, 0.0, 0.0, 0.0);
  init.v_W = Eigen::Vector3d(1.0, 0.0, 0.0);
  init.rotor_thrust_N.fill(0.125 * v.hover_thrust_N());
  Simulator sim(v, quiet_params(), world, 1, init);
  drive(&sim, 1.0, 3.5);
  EXPECT_TRUE(sim.collisions().empty()) << "contact before reaching the pillar";
  drive(&sim, 1.0, 6.0);
  ASSERT_FALSE(sim.collisions().empty());
  const CollisionEvent& e = sim.collisions().front();
  EXPECT_EQ(e.obstacle_index, 1);
  // The contact lies on the pillar's surface, at the time the front of the vehicle gets there.
  const double radial = (e.contact_W.head<2>() - Eigen::Vector2d(5.0, 0.0)).norm();
  EXPECT_NEAR(radial, 0.3, 0.01);
  EXPECT_GT(e.contact_W.z(), 0.0);
  EXPECT_LT(e.contact_W.z(), 2.0);
  const double t = static_cast<double>(e.time_ns) * 1e-9;
  EXPECT_GT(t, 3.5);
  EXPECT_LT(t, 5.5);
  EXPECT_NE(std::string(e.vehicle_part), "");
  // The vehicle is stopped by the pillar: it never gets through it.
  EXPECT_LT(sim.true_state().p_W.x(), 5.0);
}

TEST(Simulator, PitchingTheRotorsIntoTheGroundIsAGroundStrike) {
  const model::VehicleParams v;
  Simulator sim(v, quiet_params(), World(), 1, InitialState::on_ground(v, 0.0, 0.0, 0.0));
  const AttitudeHold hold(v);
  // The front rotor tips (x = L/sqrt(2) + rotor radius) reach the ground at
  // asin(wheel radius / tip x) about the axle; command 10 deg more.
  SimParams defaults;
  const double tip_x = v.arm_length_m * std::sqrt(0.5) + defaults.rotor_radius_m;
  const double strike = std::asin(v.wheel_radius_m / tip_x);
  for (int k = 0; k < 1000 && sim.collisions().empty(); ++k) {
    sim.set_rotor_thrust_command(hold.command(sim.true_state(), 0.3 * v.hover_thrust_N(), strike + 0.17, 0.0));
    sim.step();
    if (sim.collisions().empty()) {
      EXPECT_LT(test::pitch_of(sim.true_state().q_WB), strike + 0.01) << "no strike event at the strike pitch";
    }
  }
  ASSERT_FALSE(sim.collisions().empty());
  const CollisionEvent& e = sim.collisions().front();
  EXPECT_EQ(e.obstacle_index, RayHit::kGround);
  const std::string part = e.vehicle_part;
  EXPECT_TRUE(part == "rotor1" || part == "rotor3") << part;  // the front rotors
  EXPECT_NEAR(e.contact_W.z(), 0.0, 0.005);
  EXPECT_NEAR(test::pitch_of(sim.true_state().q_WB), strike, 0.02);
}

TEST(Simulator, GroundDrivingAloneIsNoCollision) {
  const model::VehicleParams v;
  Simulator sim(v, quiet_params(), World(), 1, InitialState::on_ground(v, 0.0, 0.0, 0.0));
  drive(&sim, 1.0, 2.0);
  EXPECT_TRUE(sim.collisions().empty());
  EXPECT_TRUE(sim.true_state().on_ground);
  EXPECT_TRUE(sim.odometry().on_ground);
}

// A run with every noise source on, a forest and an open-loop command sequence.
struct Recording {
  std::vector<double> trace;
  std::vector<double> sensors;
  std::vector<double> depth;  // per frame: its stamp, then every 97th coordinate
};

// With `deferred`, each depth frame is rendered by render_depth on a second thread while the next
// steps run (as the simulator component does), and joined before the next frame is due.
Recording record(std::uint64_t seed, bool deferred = false) {
  const model::VehicleParams v;
  SimParams p;  // default noise
  p.odometry.position_noise_sigma_m = 0.01;
  p.odometry.attitude_noise_sigma_rad = 0.002;
  p.depth.depth_noise_coeff_per_m = 0.005;
  p.depth.rate_hz = 30.0;
  const World world = load_world(std::string(TABV_SOURCE_DIR) + "/config/worlds/forest20.yaml");
  Simulator sim(v, p, world, seed, InitialState::on_ground(v, -8.0, 0.0, 0.0));
  sim.set_depth_deferred(deferred);
  const AttitudeHold hold(v);
  Recording r;
  DepthFrame frame;
  std::thread render;
  const auto collect = [&r](const DepthFrame& f) {
    r.depth.push_back(static_cast<double>(f.stamp_ns));
    for (std::size_t i = 0; i < f.xyz.size(); i += 97) r.depth.push_back(f.xyz[i]);
  };
  for (int k = 0; k < 1500; ++k) {
    const double t = sim.time_s();
    // Use the (noisy) odometry in the loop, so sensor noise feeds back into the trajectory.
    TrueState fb = sim.true_state();
    fb.q_WB = sim.odometry().q_WB;
    fb.w_B = sim.imu().gyro_B;
    sim.set_rotor_thrust_command(
        hold.command(fb, v.hover_thrust_N() * (0.6 + 0.5 * std::min(t, 1.0)), 0.1 * std::sin(3.0 * t), 0.5));
    const StepOutputs& out = sim.step();
    const TrueState& x = sim.true_state();
    for (int i = 0; i < 3; ++i) r.trace.push_back(x.p_W[i]);
    r.trace.push_back(x.q_WB.w());
    r.trace.push_back(x.v_W.x());
    if (out.imu) r.sensors.push_back(sim.imu().gyro_B.x());
    if (out.odometry) r.sensors.push_back(sim.odometry().p_W.y());
    if (out.rotor_speeds) r.sensors.push_back(sim.rotor_speeds().speed_rpm[1]);
    if (out.depth && !deferred) collect(sim.depth_frame());
    if (out.depth && deferred) {
      if (render.joinable()) {
        render.join();
        collect(frame);
      }
      EXPECT_EQ(sim.depth_frame().stamp_ns, 0);  // not rendered into
      EXPECT_EQ(sim.depth_request().stamp_ns, sim.time_ns());
      render = std::thread([&sim, &frame, request = sim.depth_request()] { sim.render_depth(request, &frame); });
    }
  }
  if (render.joinable()) {
    render.join();
    collect(frame);
  }
  return r;
}

bool bitwise_equal(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(Simulator, SameSeedSameTrajectoryBitwise) {
  const Recording a = record(7);
  const Recording b = record(7);
  const Recording c = record(8);
  ASSERT_GT(a.trace.size(), 1000u);
  EXPECT_TRUE(bitwise_equal(a.trace, b.trace));
  EXPECT_TRUE(bitwise_equal(a.sensors, b.sensors));
  EXPECT_TRUE(bitwise_equal(a.depth, b.depth));
  EXPECT_FALSE(bitwise_equal(a.sensors, c.sensors));
  EXPECT_FALSE(bitwise_equal(a.depth, c.depth));
  EXPECT_FALSE(bitwise_equal(a.trace, c.trace));  // noise is in the loop
}

// Frames rendered later, on another thread while the steps go on (set_depth_deferred), are the
// frames step() renders itself, and the steps are unchanged.
TEST(Simulator, DeferredDepthFramesAreTheSameFrames) {
  const Recording inline_frames = record(7);
  const Recording deferred = record(7, true);
  ASSERT_GT(inline_frames.depth.size(), 1000u);
  EXPECT_TRUE(bitwise_equal(inline_frames.trace, deferred.trace));
  EXPECT_TRUE(bitwise_equal(inline_frames.sensors, deferred.sensors));
  EXPECT_TRUE(bitwise_equal(inline_frames.depth, deferred.depth));
}

TEST(Simulator, SensorScheduleAndStamps) {
  const model::VehicleParams v;
  SimParams p = quiet_params();
  p.depth.enabled = true;
  Simulator sim(v, p, World(), 1, InitialState::on_ground(v, 0.0, 0.0, 0.0));
  int imu = 0, odom = 0, rotor = 0, depth = 0;
  std::int64_t last_depth = 0;
  std::int64_t max_gap = 0;
  for (int k = 0; k < 1000; ++k) {
    const std::int64_t t_k = sim.time_ns();
    const StepOutputs& out = sim.step();
    if (out.imu) {
      ++imu;
      EXPECT_EQ(sim.imu().stamp_ns, t_k);
    }
    if (out.rotor_speeds) {
      ++rotor;
      EXPECT_EQ(sim.rotor_speeds().stamp_ns, t_k);
    }
    if (out.odometry) {
      ++odom;
      EXPECT_EQ(sim.odometry().stamp_ns, sim.time_ns());
    }
    if (out.depth) {
      ++depth;
      EXPECT_EQ(sim.depth_frame().stamp_ns, sim.time_ns());
      if (last_depth > 0) max_gap = std::max(max_gap, sim.depth_frame().stamp_ns - last_depth);
      last_depth = sim.depth_frame().stamp_ns;
    }
  }
  EXPECT_EQ(imu, 1000);
  EXPECT_EQ(rotor, 1000);
  EXPECT_EQ(odom, 200);
  EXPECT_EQ(depth, 15);
  EXPECT_LE(max_gap, 67000000);
  EXPECT_EQ(sim.time_ns(), 1000000000);
  // Standing on the ground, the accelerometer reads +g along z_B (no noise configured).
  EXPECT_NEAR(sim.imu().accel_B.z(), v.gravity_mps2, 1e-3);
  EXPECT_LT(sim.imu().gyro_B.norm(), 1e-3);
  // The camera sees the floor in front.
  EXPECT_GT(sim.depth_frame().valid_points, 1000);
}

TEST(Simulator, OdometryAndRotorSpeedNoiseStatistics) {
  const model::VehicleParams v;
  SimParams p = quiet_params();
  p.odometry.rate_hz = 1000.0;
  p.odometry.position_noise_sigma_m = 0.02;
  p.odometry.velocity_noise_sigma_mps = 0.05;
  p.odometry.attitude_noise_sigma_rad = 0.01;
  p.odometry.angular_velocity_noise_sigma_radps = 0.03;
  p.rotor_speed.noise_sigma_rpm = 40.0;
  Simulator sim(v, p, World(), 1, InitialState::hovering(v, {0, 0, 2}, 0.0));
  std::vector<double> ep, ev, ea, ew, er;
  for (int k = 0; k < 4000; ++k) {
    sim.step();
    const TrueState& x = sim.true_state();
    const OdometrySample& o = sim.odometry();
    ep.push_back(o.p_W.x() - x.p_W.x());
    ev.push_back(o.v_W.y() - x.v_W.y());
    ew.push_back(o.w_B.z() - x.w_B.z());
    ea.push_back((x.q_WB.conjugate() * o.q_WB).vec().x() * 2.0);
    er.push_back(sim.rotor_speeds().speed_rpm[2] - x.rotor_speed_rpm[2]);
  }
  auto sd = [](const std::vector<double>& e) {
    double m = 0.0, s = 0.0;
    for (double x : e) m += x;
    m /= static_cast<double>(e.size());
    for (double x : e) s += (x - m) * (x - m);
    return std::sqrt(s / static_cast<double>(e.size() - 1));
  };
  // 4000 samples: the sample standard deviation is within 1.1 % (1 sigma); allow 5 %.
  EXPECT_NEAR(sd(ep), 0.02, 0.001);
  EXPECT_NEAR(sd(ev), 0.05, 0.0025);
  EXPECT_NEAR(sd(ew), 0.03, 0.0015);
  EXPECT_NEAR(sd(ea), 0.01, 0.0005);
  EXPECT_NEAR(sd(er), 40.0, 2.0);
}

TEST(Simulator, GeneratedModelNamesEveryPart) {
  const model::VehicleParams v;
  Simulator sim(v, quiet_params(), World(), 1, InitialState::on_ground(v, 0, 0, 0));
  for (const char* name :
       {"wheel_left_hinge", "wheel_right_hinge", "rotor1", "rotor4", "frame", "ground", "accelerometer", "gyro"}) {
    EXPECT_NE(sim.mjcf().find(name), std::string::npos) << name;
  }
}

}  // namespace
}  // namespace tabv::sim
