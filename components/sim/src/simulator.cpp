#include "tabv/sim/simulator.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "tabv/sim/mjcf.hpp"
#include "tabv/sim/plant_effects.hpp"
#include "tabv/sim/random.hpp"

namespace tabv::sim {
namespace {

// Random stream ids (one per noise source): random.hpp's table.
constexpr std::uint64_t kImuStream = stream::kImu;
constexpr std::uint64_t kOdometryStream = stream::kOdometry;
constexpr std::uint64_t kRotorStream = stream::kRotorSpeed;
constexpr std::uint64_t kDepthStream = stream::kDepth;
constexpr std::uint64_t kWindStream = stream::kWind;
constexpr std::uint64_t kVibrationStream = stream::kVibration;

constexpr int kParts = 7;  // frame, rotor1..4, wheel_left, wheel_right
constexpr const char* kPartNames[kParts] = {"frame",  "rotor1",     "rotor2",     "rotor3",
                                            "rotor4", "wheel_left", "wheel_right"};
constexpr int kMaxActivePairs = 64;

// MuJoCo's default error handler calls exit(); ours throws so that nothing crashes the process.
[[noreturn]] void mujoco_error(const char* msg) { throw std::runtime_error(std::string("MuJoCo error: ") + msg); }
void mujoco_warning(const char* /*msg*/) {
  // Warnings are counted through mjData::warning after each step.
}

std::mutex& mujoco_load_mutex() {
  static std::mutex m;  // mj_loadXML keeps global parser state
  return m;
}

void install_mujoco_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (mju_user_error == nullptr) mju_user_error = mujoco_error;
    if (mju_user_warning == nullptr) mju_user_warning = mujoco_warning;
  });
}

const char* warning_name(int i) {
  switch (i) {
    case mjWARN_INERTIA:
      return "near-singular inertia";
    case mjWARN_CONTACTFULL:
      return "contact buffer full";
    case mjWARN_CNSTRFULL:
      return "constraint buffer full";
    case mjWARN_VGEOMFULL:
      return "visual geom buffer full";
    case mjWARN_BADQPOS:
      return "bad qpos (simulation reset)";
    case mjWARN_BADQVEL:
      return "bad qvel (simulation reset)";
    case mjWARN_BADQACC:
      return "bad qacc, unstable (simulation reset)";
    case mjWARN_BADCTRL:
      return "bad ctrl";
    default:
      return "unknown";
  }
}

mjModel* load_model(const std::string& xml) {
  install_mujoco_handlers();
  std::lock_guard<std::mutex> lock(mujoco_load_mutex());
  auto vfs = std::make_unique<mjVFS>();  // ~2 MB: keep it off the stack
  mj_defaultVFS(vfs.get());
  const char* name = "tabv_vehicle.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0) {
    throw std::runtime_error("MuJoCo: cannot create the in-memory model file");
  }
  const int id = mj_findFileVFS(vfs.get(), name);
  std::memcpy(vfs->filedata[id], xml.data(), xml.size());
  char error[1000] = "";
  mjModel* m = mj_loadXML(name, vfs.get(), error, sizeof(error));
  mj_deleteVFS(vfs.get());
  mj_freeLastXML();
  if (m == nullptr) throw std::runtime_error(std::string("MuJoCo rejected the vehicle model: ") + error);
  return m;
}

int require_id(const mjModel* m, int type, const char* name) {
  const int id = mj_name2id(m, type, name);
  if (id < 0) throw std::runtime_error(std::string("MuJoCo model has no '") + name + "'");
  return id;
}

void set_message(CommandResult* r, const char* fmt, int rotor, double value, double limit) {
  std::snprintf(r->message.data(), r->message.size(), fmt, rotor, value, limit);
}

}  // namespace

// ---- small public helpers ------------------------------------------------------------------------

const char* to_string(CommandStatus status) {
  switch (status) {
    case CommandStatus::kAccepted:
      return "accepted";
    case CommandStatus::kClamped:
      return "clamped";
    case CommandStatus::kRejected:
      return "rejected";
  }
  return "?";
}

Eigen::Vector3d WrenchProfile::value(double t) const {
  if (!(t >= start_s && t < end_s)) return Eigen::Vector3d::Zero();
  if (frequency_hz == 0.0 && phase_rad == 0.0) return offset;
  return offset + amplitude * std::sin(6.283185307179586 * frequency_hz * t + phase_rad);
}

InitialState InitialState::on_ground(const model::VehicleParams& v, double x, double y, double yaw) {
  InitialState s;
  s.p_W = Eigen::Vector3d(x, y, v.contact_height_m());
  s.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  return s;
}

InitialState InitialState::hovering(const model::VehicleParams& v, const Eigen::Vector3d& p_W, double yaw) {
  InitialState s;
  s.p_W = p_W;
  s.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  s.rotor_thrust_N.fill(0.25 * v.hover_thrust_N());
  return s;
}

// ---- implementation ------------------------------------------------------------------------------

struct Simulator::Impl {
  struct Pair {
    int part;
    int obstacle;
  };

  model::VehicleParams vehicle;
  SimParams params;
  World world;
  std::string mjcf;
  mjModel* m = nullptr;
  mjData* d = nullptr;

  // MuJoCo ids.
  int base_body = -1;
  int wheel_body[2] = {-1, -1};
  int hinge_qpos[2] = {-1, -1};
  int hinge_dof[2] = {-1, -1};
  int ground_geom = -1;
  int part_geom[kParts] = {};
  int gyro_adr = -1;
  int accel_adr = -1;
  int actuator[4] = {};
  int box_first = 0;
  int cyl_first = 0;

  // Obstacle proxies: proxy slot -> obstacle index (-1 free); boxes first, then cylinders.
  int n_box_proxies = 0;
  int n_cyl_proxies = 0;
  std::vector<int> slot_obstacle;
  std::vector<int> near;
  Eigen::Vector2d proxy_center = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  double proxy_refresh_m = 0.0;

  // Motors. command_N is the last command received; the motors follow applied_command_N, the
  // one received rotor_command_latency before (the same without latency).
  struct TimedCommand {
    std::int64_t time_ns = 0;
    std::array<double, 4> thrust_N{};
  };
  std::array<double, 4> speed_rpm{};
  std::array<double, 4> command_N{};
  std::array<double, 4> applied_command_N{};
  std::array<double, 4> thrust_oge_N{};  // true thrusts out of ground effect (the actuators')
  FixedQueue<TimedCommand> command_queue;
  std::int64_t command_latency_ns = 0;
  double alpha_up = 0.0;
  double alpha_down = 0.0;
  // Leapfrog: MuJoCo's qvel is the velocity half a step before the state's time; reported
  // velocities are qvel + velocity_lead_s * qacc (qacc of the last dynamics evaluation).
  double velocity_lead_s = 0.0;

  // Time and schedule (ns).
  std::int64_t dt_ns = 0;
  std::int64_t time_ns = 0;
  std::int64_t steps = 0;
  std::int64_t imu_period = 0, odom_period = 0, rotor_period = 0, depth_period = 0;
  std::int64_t next_imu = 0, next_odom = 0, next_rotor = 0, next_depth = 0;

  // Sensors and outputs.
  ImuNoiseModel imu_model;
  Rng odom_rng;
  Rng rotor_rng;
  DepthCamera camera;
  bool depth_deferred = false;
  DepthRequest depth_request;
  ImuSample imu;
  OdometrySample odom;
  RotorSpeedSample rotor;
  DepthFrame depth;
  TrueState truth;
  StepOutputs outputs;
  PhysicsStatus status;
  int warning_seen[mjNWARNING] = {};

  // Collisions.
  std::vector<CollisionEvent> collisions;
  std::array<Pair, kMaxActivePairs> active{};
  int n_active = 0;
  std::array<double, 2> wheel_fn{};

  ExternalDisturbance disturbance;

  // The realistic plant (all off with the ideal profile): the true plant's parameters, and which
  // effects are on.
  std::uint64_t seed = 0;
  TruePlant plant;
  bool rotor_drag = false;
  bool ground_effect = false;
  bool vibration = false;
  bool wind = false;
  double body_drag_coeff = 0.0;
  double hover_speed_rpm = 0.0;
  FixedQueue<OdometrySample> odom_queue;  // sampled, not yet delivered (odometry latency)
  std::int64_t odom_latency_ns = 0;
  GaussMarkov3 gust;
  Rng vibration_rng;

  Impl(const model::VehicleParams& v, const SimParams& p, World w, std::uint64_t seed_)
      : vehicle(v),
        params(p),
        world(std::move(w)),
        imu_model(p.imu, 1.0 / p.imu.rate_hz, mix_seed(seed_, kImuStream)),
        odom_rng(seed_, kOdometryStream),
        rotor_rng(seed_, kRotorStream),
        camera(p.depth, mix_seed(seed_, kDepthStream)),
        seed(seed_),
        plant(draw_true_plant(p, seed_)),
        gust(p.realistic.wind.gust_sigma_mps, p.realistic.wind.gust_time_constant_s, p.timestep_s,
             mix_seed(seed_, kWindStream)),
        vibration_rng(seed_, kVibrationStream) {
    const RealisticPlantParams& r = p.realistic;
    const bool realistic = p.plant == PlantProfile::kRealistic;
    rotor_drag = realistic && r.rotor_drag.enabled;
    ground_effect = realistic && r.ground_effect.enabled;
    vibration = realistic && r.vibration.enabled;
    wind = realistic && r.wind.enabled;
    body_drag_coeff = realistic ? r.body_drag.coeff_kg_per_m : 0.0;
    hover_speed_rpm = v.rotor_speed_from_thrust_rpm(0.25 * v.hover_thrust_N());
    const double dt = p.timestep_s;
    command_latency_ns = std::llround(p.rotor_command_latency_s() * 1e9);
    odom_latency_ns = std::llround(p.odometry_latency_s() * 1e9);
    // Sized once: one command per step, and the odometry samples of one latency, are in flight.
    command_queue =
        FixedQueue<TimedCommand>(static_cast<std::size_t>(std::llround(command_latency_ns * 1e-9 / dt)) + 1);
    const double odom_period_s = 1.0 / p.odometry.rate_hz;
    odom_queue = FixedQueue<OdometrySample>(static_cast<std::size_t>(odom_latency_ns * 1e-9 / odom_period_s) + 2);
  }

  ~Impl() { free_mujoco(); }

  void free_mujoco() {
    if (d != nullptr) mj_deleteData(d);
    if (m != nullptr) mj_deleteModel(m);
    d = nullptr;
    m = nullptr;
  }

  double vehicle_radius() const {
    const double wheel = 0.5 * vehicle.track_width_m + vehicle.wheel_radius_m + std::abs(vehicle.axle_offset_z_m);
    const double rotor_tip = vehicle.arm_length_m + params.rotor_radius_m;
    return std::max({wheel, rotor_tip, params.frame_half_size_m.norm()});
  }

  // Upper bound on the number of boxes and cylinders within the proxy radius of any point.
  void size_proxy_pools() {
    const double spacing = 1.0;
    const double radius = params.obstacle_proxy_radius_m + spacing * std::sqrt(0.5);
    Eigen::AlignedBox2d area;
    for (const Obstacle& o : world.obstacles()) area.extend(o.footprint_aabb());
    if (world.obstacles().empty()) return;
    const Eigen::Vector2d lo = area.min() - Eigen::Vector2d::Constant(params.obstacle_proxy_radius_m);
    const Eigen::Vector2d hi = area.max() + Eigen::Vector2d::Constant(params.obstacle_proxy_radius_m);
    std::vector<int> found;
    for (double x = lo.x(); x <= hi.x() + spacing; x += spacing) {
      for (double y = lo.y(); y <= hi.y() + spacing; y += spacing) {
        found.clear();
        world.obstacles_near(Eigen::Vector2d(x, y), radius, &found);
        int boxes = 0;
        for (int i : found) boxes += world.obstacles()[static_cast<std::size_t>(i)].shape == Obstacle::Shape::kBox;
        n_box_proxies = std::max(n_box_proxies, boxes);
        n_cyl_proxies = std::max(n_cyl_proxies, static_cast<int>(found.size()) - boxes);
      }
    }
  }

  void build_model() {
    SimParams true_params = params;
    true_params.mismatch = plant.mismatch;
    mjcf = build_mjcf(vehicle, true_params, n_box_proxies, n_cyl_proxies);
    mjModel* new_m = load_model(mjcf);
    mjData* new_d = mj_makeData(new_m);
    if (new_d == nullptr) {
      mj_deleteModel(new_m);
      throw std::runtime_error("MuJoCo: cannot allocate mjData");
    }
    free_mujoco();
    m = new_m;
    d = new_d;
    base_body = require_id(m, mjOBJ_BODY, "base");
    const char* wheels[2] = {"wheel_left", "wheel_right"};
    for (int s = 0; s < 2; ++s) {
      wheel_body[s] = require_id(m, mjOBJ_BODY, wheels[s]);
      const int j = require_id(m, mjOBJ_JOINT, (std::string(wheels[s]) + "_hinge").c_str());
      hinge_qpos[s] = m->jnt_qposadr[j];
      hinge_dof[s] = m->jnt_dofadr[j];
    }
    ground_geom = require_id(m, mjOBJ_GEOM, "ground");
    part_geom[0] = require_id(m, mjOBJ_GEOM, "frame");
    for (int i = 0; i < 4; ++i) {
      part_geom[1 + i] = require_id(m, mjOBJ_GEOM, (std::string(kPartNames[1 + i]) + "_disc").c_str());
      actuator[i] = require_id(m, mjOBJ_ACTUATOR, kPartNames[1 + i]);
    }
    part_geom[5] = require_id(m, mjOBJ_GEOM, "wheel_left");
    part_geom[6] = require_id(m, mjOBJ_GEOM, "wheel_right");
    gyro_adr = m->sensor_adr[require_id(m, mjOBJ_SENSOR, "gyro")];
    accel_adr = m->sensor_adr[require_id(m, mjOBJ_SENSOR, "accel")];
    box_first = n_box_proxies > 0 ? require_id(m, mjOBJ_GEOM, "box_proxy_0") : 0;
    cyl_first = n_cyl_proxies > 0 ? require_id(m, mjOBJ_GEOM, "cylinder_proxy_0") : 0;
    slot_obstacle.assign(static_cast<std::size_t>(n_box_proxies + n_cyl_proxies), -1);
    proxy_center.setConstant(std::numeric_limits<double>::infinity());
  }

  int part_of_geom(int g) const {
    for (int i = 0; i < kParts; ++i) {
      if (part_geom[i] == g) return i;
    }
    return -1;
  }

  // Obstacle index of a proxy geom, RayHit::kGround for the ground, kNone otherwise.
  int obstacle_of_geom(int g) const {
    if (g == ground_geom) return RayHit::kGround;
    if (n_box_proxies > 0 && g >= box_first && g < box_first + n_box_proxies) {
      return slot_obstacle[static_cast<std::size_t>(g - box_first)];
    }
    if (n_cyl_proxies > 0 && g >= cyl_first && g < cyl_first + n_cyl_proxies) {
      return slot_obstacle[static_cast<std::size_t>(n_box_proxies + g - cyl_first)];
    }
    return RayHit::kNone;
  }

  void park(int g) {
    m->geom_contype[g] = 0;
    m->geom_conaffinity[g] = 0;
    m->geom_pos[3 * g + 0] = 0.0;
    m->geom_pos[3 * g + 1] = 0.0;
    m->geom_pos[3 * g + 2] = -100.0;
  }

  void place(int g, const Obstacle& o) {
    const double hz = 0.5 * o.height_m;
    m->geom_pos[3 * g + 0] = o.center_xy_m.x();
    m->geom_pos[3 * g + 1] = o.center_xy_m.y();
    m->geom_pos[3 * g + 2] = o.base_z_m + hz;
    if (o.shape == Obstacle::Shape::kBox) {
      m->geom_quat[4 * g + 0] = std::cos(0.5 * o.yaw_rad);
      m->geom_quat[4 * g + 1] = 0.0;
      m->geom_quat[4 * g + 2] = 0.0;
      m->geom_quat[4 * g + 3] = std::sin(0.5 * o.yaw_rad);
      m->geom_size[3 * g + 0] = o.half_size_xy_m.x();
      m->geom_size[3 * g + 1] = o.half_size_xy_m.y();
      m->geom_size[3 * g + 2] = hz;
      m->geom_rbound[g] = std::sqrt(o.half_size_xy_m.squaredNorm() + hz * hz);
    } else {
      m->geom_size[3 * g + 0] = o.radius_m;
      m->geom_size[3 * g + 1] = hz;
      m->geom_rbound[g] = std::sqrt(o.radius_m * o.radius_m + hz * hz);
    }
    m->geom_contype[g] = 2;
    m->geom_conaffinity[g] = 1;
  }

  // Puts the obstacles near the vehicle into the MuJoCo proxy geoms (only when it has moved).
  void refresh_proxies(bool force) {
    if (n_box_proxies + n_cyl_proxies == 0) return;
    const Eigen::Vector2d p(d->qpos[0], d->qpos[1]);
    if (!force && (p - proxy_center).norm() < proxy_refresh_m) return;
    proxy_center = p;
    near.clear();
    world.obstacles_near(p, params.obstacle_proxy_radius_m, &near);
    const auto& obs = world.obstacles();
    int boxes = 0;
    int cylinders = 0;
    for (int i : near) {
      if (obs[static_cast<std::size_t>(i)].shape == Obstacle::Shape::kBox)
        ++boxes;
      else
        ++cylinders;
    }
    if (boxes > n_box_proxies || cylinders > n_cyl_proxies) {
      // Cannot happen with the pool sizing above; keep the nearest ones if it does.
      ++status.obstacle_proxy_overflows;
      std::sort(near.begin(), near.end(), [&](int a, int b) {
        const Eigen::Vector3d q(p.x(), p.y(), d->qpos[2]);
        return obstacle_signed_distance(obs[static_cast<std::size_t>(a)], q) <
               obstacle_signed_distance(obs[static_cast<std::size_t>(b)], q);
      });
    }
    int next_box = 0;
    int next_cyl = 0;
    std::fill(slot_obstacle.begin(), slot_obstacle.end(), -1);
    for (int i : near) {
      const Obstacle& o = obs[static_cast<std::size_t>(i)];
      if (o.shape == Obstacle::Shape::kBox && next_box < n_box_proxies) {
        slot_obstacle[static_cast<std::size_t>(next_box)] = i;
        place(box_first + next_box++, o);
      } else if (o.shape == Obstacle::Shape::kCylinder && next_cyl < n_cyl_proxies) {
        slot_obstacle[static_cast<std::size_t>(n_box_proxies + next_cyl)] = i;
        place(cyl_first + next_cyl++, o);
      }
    }
    for (int s = next_box; s < n_box_proxies; ++s) park(box_first + s);
    for (int s = next_cyl; s < n_cyl_proxies; ++s) park(cyl_first + s);
  }

  void set_state(const InitialState& s) {
    mj_resetData(m, d);
    const Eigen::Quaterniond q = s.q_WB.normalized();
    for (int i = 0; i < 3; ++i) d->qpos[i] = s.p_W[i];
    d->qpos[3] = q.w();
    d->qpos[4] = q.x();
    d->qpos[5] = q.y();
    d->qpos[6] = q.z();
    for (int i = 0; i < 3; ++i) d->qvel[i] = s.v_W[i];
    for (int i = 0; i < 3; ++i) d->qvel[3 + i] = s.w_B[i];
    // Wheels rolling without slip: absolute spin v_x^B / r, relative to the body minus its pitch rate.
    const double vx_B = (q.conjugate() * s.v_W).x();
    for (int side = 0; side < 2; ++side) {
      d->qvel[hinge_dof[side]] = vx_B / vehicle.wheel_radius_m - s.w_B.y();
    }
    // The initial dynamics evaluation sees the initial rotor thrusts and external forces (velocity-
    // dependent ones too: the leapfrog start below needs the true initial acceleration).
    truth.v_W = s.v_W;
    truth.w_B = s.w_B;
    const Eigen::Matrix3d R_WB = q.toRotationMatrix();
    set_rotor_forces(R_WB);
    set_external_forces(0.0, R_WB);
    refresh_proxies(true);
    mj_forward(m, d);
    // Leapfrog start: v(-dt/2) = v(0) - dt/2 a(0).
    for (int i = 0; i < m->nv; ++i) d->qvel[i] -= velocity_lead_s * d->qacc[i];
  }

  void update_truth() {
    truth.time_ns = time_ns;
    truth.p_W = Eigen::Vector3d(d->qpos[0], d->qpos[1], d->qpos[2]);
    truth.q_WB = Eigen::Quaterniond(d->qpos[3], d->qpos[4], d->qpos[5], d->qpos[6]).normalized();
    const double h = velocity_lead_s;
    truth.v_W = Eigen::Vector3d(d->qvel[0] + h * d->qacc[0], d->qvel[1] + h * d->qacc[1], d->qvel[2] + h * d->qacc[2]);
    truth.w_B = Eigen::Vector3d(d->qvel[3] + h * d->qacc[3], d->qvel[4] + h * d->qacc[4], d->qvel[5] + h * d->qacc[5]);
    for (int s = 0; s < 2; ++s) {
      truth.wheel_speed_radps[s] = d->qvel[hinge_dof[s]] + h * d->qacc[hinge_dof[s]];
    }
    truth.wheel_normal_force_N = wheel_fn;
    truth.rotor_thrust_command_N = command_N;
    truth.on_ground = std::max(wheel_fn[0], wheel_fn[1]) > params.ground_contact_force_threshold_N;
  }

  // The odometry measurement of the state after the last step (delivered at once, or later with
  // latency).
  OdometrySample measure_odometry() {
    const OdometryParams& p = params.odometry;
    OdometrySample sample;
    sample.stamp_ns = time_ns;
    sample.on_ground = truth.on_ground;
    for (int i = 0; i < 3; ++i) {
      sample.p_W[i] = truth.p_W[i] + odom_rng.normal(p.position_noise_sigma_m);
      sample.v_W[i] = truth.v_W[i] + odom_rng.normal(p.velocity_noise_sigma_mps);
      sample.w_B[i] = truth.w_B[i] + odom_rng.normal(p.angular_velocity_noise_sigma_radps);
    }
    Eigen::Vector3d dtheta;
    for (int i = 0; i < 3; ++i) dtheta[i] = odom_rng.normal(p.attitude_noise_sigma_rad);
    sample.q_WB = truth.q_WB;
    if (p.attitude_noise_sigma_rad > 0.0) {
      const double angle = dtheta.norm();
      if (angle > 0.0) sample.q_WB = truth.q_WB * Eigen::Quaterniond(Eigen::AngleAxisd(angle, dtheta / angle));
    }
    return sample;
  }

  // The motor command of the step from t_k: the last one received at least command_latency_ns
  // before (the initial command until then).
  void apply_command_latency() {
    command_queue.push({time_ns, command_N});
    while (!command_queue.empty() && command_queue.front().time_ns + command_latency_ns <= time_ns) {
      applied_command_N = command_queue.pop().thrust_N;
    }
  }

  // Rotor drag, ground effect and body drag of the step from t_k as a force and a torque about
  // the base body's centre of mass in W (where xfrc_applied acts), from the state at t_k and the
  // rotor thrusts of the step (set_rotor_forces).
  void aerodynamic_wrench(const Eigen::Matrix3d& R_WB, const Eigen::Vector3d& wind_W, Eigen::Vector3d* force_W,
                          Eigen::Vector3d* torque_W) const {
    const Eigen::Vector3d p_W(d->qpos[0], d->qpos[1], d->qpos[2]);
    const Eigen::Vector3d com_W = p_W + R_WB * Eigen::Vector3d(m->body_ipos + 3 * base_body);
    force_W->setZero();
    torque_W->setZero();
    for (int i = 0; i < 4; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      const Eigen::Vector3d r_B = vehicle.rotor_position_B(i);
      Eigen::Vector3d f_B(0.0, 0.0, truth.rotor_thrust_N[k] - thrust_oge_N[k]);
      if (rotor_drag) {
        const Eigen::Vector3d v_hub_B = R_WB.transpose() * (truth.v_W - wind_W) + truth.w_B.cross(r_B);
        f_B += rotor_drag_B_N(params.realistic.rotor_drag.coeff_kg_per_s, truth.rotor_speed_rpm[k], hover_speed_rpm,
                              v_hub_B);
      }
      const Eigen::Vector3d f_W = R_WB * f_B;
      *force_W += f_W;
      *torque_W += (p_W + R_WB * r_B - com_W).cross(f_W);
    }
    const Eigen::Vector3d v_air_W = truth.v_W - wind_W;
    *force_W -= body_drag_coeff * v_air_W.norm() * v_air_W;
  }

  // The rotors' forces of the step from the current state (rotor speeds and pose): the actuator
  // applies each rotor's thrust out of ground effect (along z_B, and its reaction torque c_m / c_t
  // times it); the ground effect's extra thrust is an external force at the hub
  // (set_external_forces), so that it leaves the reaction torque as it is.
  void set_rotor_forces(const Eigen::Matrix3d& R_WB) {
    for (int i = 0; i < 4; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      thrust_oge_N[k] = plant.rotor_thrust_scale[k] * vehicle.rotor_thrust_from_speed_N(speed_rpm[k]);
      double ratio = 1.0;
      if (ground_effect) {
        const double z = d->qpos[2] + (R_WB * vehicle.rotor_position_B(i)).z();
        ratio = ground_effect_thrust_ratio(z, params.rotor_radius_m, params.realistic.ground_effect.max_thrust_ratio);
      }
      truth.rotor_speed_rpm[k] = speed_rpm[k];
      truth.rotor_thrust_N[k] = ratio * thrust_oge_N[k];
      d->ctrl[actuator[i]] = thrust_oge_N[k];
    }
  }

  // xfrc_applied for the step from time t_s: the external disturbance at the true centre of mass
  // (xfrc_applied acts at the body's CoM, in W), with the realistic plant the aerodynamics (rotor
  // drag, the ground effect's extra thrust, body drag) from the state at t_s and the wind then, and
  // the wheels' rolling resistance.
  void set_external_forces(double t_s, const Eigen::Matrix3d& R_WB) {
    Eigen::Vector3d f_W = disturbance.force_W_N.value(t_s);
    Eigen::Vector3d tau_W = R_WB * disturbance.torque_B_Nm.value(t_s);
    if (params.plant == PlantProfile::kRealistic) {
      truth.wind_W_mps =
          wind ? Eigen::Vector3d(params.realistic.wind.steady_W_mps + gust.value()) : Eigen::Vector3d::Zero();
      Eigen::Vector3d f_aero;
      Eigen::Vector3d tau_aero;
      aerodynamic_wrench(R_WB, truth.wind_W_mps, &f_aero, &tau_aero);
      f_W += f_aero;
      tau_W += tau_aero;
    }
    mjtNum* xf = d->xfrc_applied + 6 * base_body;
    for (int i = 0; i < 3; ++i) {
      xf[i] = f_W[i];
      xf[3 + i] = tau_W[i];
    }
    // Rolling resistance: an external torque on each wheel about its axle, C_rr F_n r, opposing the
    // wheel's absolute spin (the ground's offset normal force; no reaction on the body).
    const Eigen::Vector3d axle_W = R_WB.col(1);
    for (int side = 0; side < 2; ++side) {
      const double spin = d->qvel[hinge_dof[side]] + d->qvel[4];  // relative + body pitch rate
      const double rim_speed = spin * vehicle.wheel_radius_m;
      const double torque = -vehicle.rolling_resistance_coeff * wheel_fn[static_cast<std::size_t>(side)] *
                            vehicle.wheel_radius_m * std::tanh(rim_speed / params.rolling_speed_epsilon_mps);
      mjtNum* xw = d->xfrc_applied + 6 * wheel_body[side];
      for (int i = 0; i < 3; ++i) {
        xw[i] = 0.0;
        xw[3 + i] = torque * axle_W[i];
      }
    }
  }

  // Contacts after the step: wheel loads, and collision pairs whose contact begins now.
  void process_contacts() {
    wheel_fn = {0.0, 0.0};
    std::array<Pair, kMaxActivePairs> current{};
    int n_current = 0;
    for (int c = 0; c < d->ncon; ++c) {
      const mjContact& con = d->contact[c];
      int part = part_of_geom(con.geom1);
      int other = con.geom2;
      if (part < 0) {
        part = part_of_geom(con.geom2);
        other = con.geom1;
      }
      if (part < 0) continue;
      const int obstacle = obstacle_of_geom(other);
      if (obstacle == RayHit::kNone) continue;
      if (obstacle == RayHit::kGround && part >= 5) {
        mjtNum f[6];
        mj_contactForce(m, d, c, f);
        wheel_fn[static_cast<std::size_t>(part - 5)] += f[0];
        continue;
      }
      bool known = false;
      for (int k = 0; k < n_current; ++k) {
        known = known || (current[static_cast<std::size_t>(k)].part == part &&
                          current[static_cast<std::size_t>(k)].obstacle == obstacle);
      }
      if (known || n_current == kMaxActivePairs) continue;
      current[static_cast<std::size_t>(n_current++)] = {part, obstacle};
      bool was_active = false;
      for (int k = 0; k < n_active; ++k) {
        was_active = was_active || (active[static_cast<std::size_t>(k)].part == part &&
                                    active[static_cast<std::size_t>(k)].obstacle == obstacle);
      }
      if (!was_active) {
        CollisionEvent e;
        e.time_ns = time_ns;
        e.contact_W = Eigen::Vector3d(con.pos[0], con.pos[1], con.pos[2]);
        e.obstacle_index = obstacle;
        e.vehicle_part = kPartNames[part];
        e.penetration_m = std::max(0.0, -con.dist);
        collisions.push_back(e);
        ++outputs.new_collisions;
      }
    }
    active = current;
    n_active = n_current;
  }

  void check_warnings() {
    for (int i = 0; i < mjNWARNING; ++i) {
      if (d->warning[i].number != warning_seen[i]) {
        status.warnings += d->warning[i].number - warning_seen[i];
        warning_seen[i] = d->warning[i].number;
        status.message =
            std::string("MuJoCo warning at t = ") + std::to_string(time_ns * 1e-9) + " s: " + warning_name(i);
        if (i == mjWARN_BADQPOS || i == mjWARN_BADQVEL || i == mjWARN_BADQACC) status.ok = false;
      }
    }
  }
};

// ---- Simulator -----------------------------------------------------------------------------------

Simulator::Simulator(const model::VehicleParams& vehicle, const SimParams& params, World world, std::uint64_t seed,
                     const InitialState& initial) {
  std::string error;
  if (!vehicle.IsValid(&error)) throw std::invalid_argument("vehicle params: " + error);
  if (!params.IsValid(&error)) throw std::invalid_argument("sim params: " + error);
  for (int i = 0; i < 4; ++i) {
    const double t = initial.rotor_thrust_N[static_cast<std::size_t>(i)];
    if (!(t >= vehicle.rotor_thrust_min_N && t <= vehicle.rotor_thrust_max_N)) {
      throw std::invalid_argument("initial state: rotor_thrust_N[" + std::to_string(i) +
                                  "] outside [rotor_thrust_min_N, rotor_thrust_max_N]");
    }
  }
  if (!initial.p_W.allFinite() || !initial.v_W.allFinite() || !initial.w_B.allFinite() ||
      !initial.q_WB.coeffs().allFinite() || initial.q_WB.norm() < 1e-6) {
    throw std::invalid_argument("initial state: must be finite with a non-zero quaternion");
  }
  impl_ = std::make_unique<Impl>(vehicle, params, std::move(world), seed);
  Impl& s = *impl_;
  const double radius = s.vehicle_radius();
  if (params.obstacle_proxy_radius_m < radius + 0.2) {
    throw std::invalid_argument("sim params: obstacle_proxy_radius_m must exceed the vehicle radius (" +
                                std::to_string(radius) + " m) by at least 0.2 m");
  }
  s.proxy_refresh_m = 0.5 * (params.obstacle_proxy_radius_m - radius);
  s.size_proxy_pools();
  s.near.reserve(static_cast<std::size_t>(s.n_box_proxies + s.n_cyl_proxies) + 16);
  try {
    s.build_model();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("sim params: ") + e.what());
  }

  s.dt_ns = static_cast<std::int64_t>(std::llround(params.timestep_s * 1e9));
  s.imu_period = static_cast<std::int64_t>(std::llround(1e9 / params.imu.rate_hz));
  s.odom_period = static_cast<std::int64_t>(std::llround(1e9 / params.odometry.rate_hz));
  s.rotor_period = static_cast<std::int64_t>(std::llround(1e9 / params.rotor_speed.rate_hz));
  s.depth_period = static_cast<std::int64_t>(std::llround(1e9 / params.depth.rate_hz));
  s.next_imu = 0;
  s.next_rotor = 0;
  s.next_odom = s.odom_period;  // odometry at t = 0 is produced by the constructor
  s.next_depth = 0;             // first frame after the first step
  s.velocity_lead_s = params.integrator == Integrator::kLeapfrog ? 0.5 * params.timestep_s : 0.0;
  s.alpha_up = 1.0 - std::exp(-params.timestep_s / vehicle.motor_time_constant_up_s);
  s.alpha_down = 1.0 - std::exp(-params.timestep_s / vehicle.motor_time_constant_down_s);
  for (int i = 0; i < 4; ++i) {
    s.command_N[static_cast<std::size_t>(i)] = initial.rotor_thrust_N[static_cast<std::size_t>(i)];
    s.speed_rpm[static_cast<std::size_t>(i)] =
        vehicle.rotor_speed_from_thrust_rpm(initial.rotor_thrust_N[static_cast<std::size_t>(i)]);
  }
  s.applied_command_N = s.command_N;
  s.collisions.reserve(1024);
  s.camera.prepare(&s.depth);
  s.set_state(initial);
  s.process_contacts();
  s.outputs = StepOutputs{};
  s.collisions.clear();  // contacts present at start (e.g. wheels on the ground) are not events
  s.update_truth();
  // The state at t = 0 is known at once, also with odometry latency (the next sample delivered is
  // that of one odometry period, at the period plus the latency).
  s.odom = s.measure_odometry();
}

Simulator::~Simulator() = default;

CommandResult Simulator::set_rotor_thrust_command(const std::array<double, 4>& thrust_N) {
  Impl& s = *impl_;
  CommandResult r;
  for (int i = 0; i < 4; ++i) {
    if (!std::isfinite(thrust_N[static_cast<std::size_t>(i)])) {
      r.status = CommandStatus::kRejected;
      std::snprintf(r.message.data(), r.message.size(),
                    "rotor %d thrust command is %g: command rejected, previous command kept", i + 1,
                    thrust_N[static_cast<std::size_t>(i)]);
      ++s.status.commands_rejected;
      return r;
    }
  }
  const double lo = s.vehicle.rotor_thrust_min_N;
  const double hi = s.vehicle.rotor_thrust_max_N;
  for (int i = 0; i < 4; ++i) {
    const double t = thrust_N[static_cast<std::size_t>(i)];
    double clamped = t;
    if (t < lo) {
      clamped = lo;
      if (r.status == CommandStatus::kAccepted) {
        set_message(&r, "rotor %d thrust command %g N below the minimum %g N: clamped", i + 1, t, lo);
      }
      r.status = CommandStatus::kClamped;
    } else if (t > hi) {
      clamped = hi;
      if (r.status == CommandStatus::kAccepted) {
        set_message(&r, "rotor %d thrust command %g N above the maximum %g N: clamped", i + 1, t, hi);
      }
      r.status = CommandStatus::kClamped;
    }
    s.command_N[static_cast<std::size_t>(i)] = clamped;
  }
  if (r.status == CommandStatus::kClamped) ++s.status.commands_clamped;
  s.truth.rotor_thrust_command_N = s.command_N;
  return r;
}

const StepOutputs& Simulator::step() {
  Impl& s = *impl_;
  mjModel* m = s.m;
  mjData* d = s.d;
  s.outputs = StepOutputs{};
  const double t_k = static_cast<double>(s.time_ns) * 1e-9;

  const Eigen::Quaterniond q_WB(d->qpos[3], d->qpos[4], d->qpos[5], d->qpos[6]);
  const Eigen::Matrix3d R_WB = q_WB.normalized().toRotationMatrix();

  // 1. Rotors: the thrust s_i c_t rpm(t_k)^2 (s_i the rotor's true thrust scale, 1 for the ideal
  //    plant) times the ground effect of the rotor's height at t_k is held during the step; then
  //    the first-order motor dynamics move the speed to rpm(t_{k+1}) towards the commanded speed
  //    (exact discretisation), so samples of the speed follow the continuous step response exactly.
  //    The command is the one received command_latency_ns before (the last one without latency).
  s.apply_command_latency();
  s.set_rotor_forces(R_WB);
  for (std::size_t k = 0; k < 4; ++k) {
    const double target = s.vehicle.rotor_speed_from_thrust_rpm(s.applied_command_N[k]);
    const double alpha = target > s.speed_rpm[k] ? s.alpha_up : s.alpha_down;
    s.speed_rpm[k] += alpha * (target - s.speed_rpm[k]);
  }
  s.truth.applied_rotor_thrust_command_N = s.applied_command_N;

  // 2. External wrench, aerodynamics and rolling resistance at t_k; the gust moves on to t_{k+1}.
  s.set_external_forces(t_k, R_WB);
  if (s.wind) s.gust.step();

  // IMU and rotor speeds are sampled at t_k (MuJoCo evaluates the sensors before integrating).
  const bool imu_due = s.params.imu.enabled && s.time_ns >= s.next_imu;
  const bool rotor_due = s.params.rotor_speed.enabled && s.time_ns >= s.next_rotor;
  const std::int64_t stamp_k = s.time_ns;

  // 3. Physics.
  s.refresh_proxies(false);
  mj_step(m, d);
  s.time_ns += s.dt_ns;
  ++s.steps;
  s.check_warnings();
  s.process_contacts();
  s.update_truth();

  // 4. Outputs.
  if (imu_due) {
    // The gyro sensor saw the step's starting velocity; with leapfrog that is v(t_k - dt/2).
    const double lead = s.velocity_lead_s;
    const Eigen::Vector3d gyro(d->sensordata[s.gyro_adr] + lead * d->qacc[3],
                               d->sensordata[s.gyro_adr + 1] + lead * d->qacc[4],
                               d->sensordata[s.gyro_adr + 2] + lead * d->qacc[5]);
    const Eigen::Vector3d accel(d->sensordata[s.accel_adr], d->sensordata[s.accel_adr + 1],
                                d->sensordata[s.accel_adr + 2]);
    s.imu_model.sample(gyro, accel, stamp_k, &s.imu);
    if (s.vibration) {
      const double scale = vibration_scale(s.truth.rotor_speed_rpm, s.hover_speed_rpm);
      const VibrationParams& vib = s.params.realistic.vibration;
      for (int i = 0; i < 3; ++i) {
        s.imu.accel_B[i] += s.vibration_rng.normal(scale * vib.accel_sigma_at_hover_mps2);
        s.imu.gyro_B[i] += s.vibration_rng.normal(scale * vib.gyro_sigma_at_hover_radps);
      }
    }
    s.next_imu += s.imu_period;
    s.outputs.imu = true;
  }
  if (rotor_due) {
    s.rotor.stamp_ns = stamp_k;
    for (std::size_t i = 0; i < 4; ++i) {
      s.rotor.speed_rpm[i] = s.truth.rotor_speed_rpm[i] + s.rotor_rng.normal(s.params.rotor_speed.noise_sigma_rpm);
    }
    s.next_rotor += s.rotor_period;
    s.outputs.rotor_speeds = true;
  }
  if (s.params.odometry.enabled && s.time_ns >= s.next_odom) {
    s.odom_queue.push(s.measure_odometry());
    s.next_odom += s.odom_period;
  }
  // Delivered odom_latency_ns after the stamp (at once without latency).
  while (!s.odom_queue.empty() && s.odom_queue.front().stamp_ns + s.odom_latency_ns <= s.time_ns) {
    s.odom = s.odom_queue.pop();
    s.outputs.odometry = true;
  }
  if (s.params.depth.enabled && s.time_ns >= s.next_depth) {
    if (s.depth_deferred) {
      s.depth_request = {s.time_ns, s.truth.p_W, s.truth.q_WB};
    } else {
      s.camera.render(s.world, s.truth.p_W, s.truth.q_WB, s.time_ns, &s.depth);
    }
    s.next_depth += s.depth_period;
    s.outputs.depth = true;
  }
  return s.outputs;
}

std::int64_t Simulator::time_ns() const { return impl_->time_ns; }
double Simulator::time_s() const { return static_cast<double>(impl_->time_ns) * 1e-9; }
std::int64_t Simulator::next_depth_ns() const {
  return impl_->params.depth.enabled ? impl_->next_depth : std::numeric_limits<std::int64_t>::max();
}
std::int64_t Simulator::step_count() const { return impl_->steps; }
double Simulator::timestep_s() const { return impl_->params.timestep_s; }
const TrueState& Simulator::true_state() const { return impl_->truth; }
const ImuSample& Simulator::imu() const { return impl_->imu; }
const OdometrySample& Simulator::odometry() const { return impl_->odom; }
const RotorSpeedSample& Simulator::rotor_speeds() const { return impl_->rotor; }
const DepthFrame& Simulator::depth_frame() const { return impl_->depth; }
void Simulator::set_depth_deferred(bool deferred) { impl_->depth_deferred = deferred; }
const DepthRequest& Simulator::depth_request() const { return impl_->depth_request; }
void Simulator::render_depth(const DepthRequest& request, DepthFrame* frame) {
  impl_->camera.render(impl_->world, request.p_WB, request.q_WB, request.stamp_ns, frame);
}
const std::vector<CollisionEvent>& Simulator::collisions() const { return impl_->collisions; }
const PhysicsStatus& Simulator::physics_status() const { return impl_->status; }
const World& Simulator::world() const { return impl_->world; }
const SimParams& Simulator::params() const { return impl_->params; }
const model::VehicleParams& Simulator::vehicle() const { return impl_->vehicle; }
const TruePlant& Simulator::true_plant() const { return impl_->plant; }
const std::string& Simulator::mjcf() const { return impl_->mjcf; }

void Simulator::set_external_disturbance(const ExternalDisturbance& disturbance) { impl_->disturbance = disturbance; }

void Simulator::set_plant_mismatch(const PlantMismatch& mismatch) {
  Impl& s = *impl_;
  SimParams p = s.params;
  p.mismatch = mismatch;
  std::string error;
  if (!p.IsValid(&error)) throw std::invalid_argument("sim params: " + error);
  // Keep the state through the rebuild (same joints, so the same qpos/qvel layout).
  std::vector<mjtNum> qpos(s.d->qpos, s.d->qpos + s.m->nq);
  std::vector<mjtNum> qvel(s.d->qvel, s.d->qvel + s.m->nv);
  std::vector<mjtNum> warm(s.d->qacc_warmstart, s.d->qacc_warmstart + s.m->nv);
  const SimParams old = s.params;
  const TruePlant old_plant = s.plant;
  s.params = p;
  s.plant = draw_true_plant(p, s.seed);  // the same draws on top of the new mismatch
  try {
    s.build_model();  // replaces the MuJoCo model only once the new one is built
  } catch (const std::invalid_argument& e) {
    s.params = old;
    s.plant = old_plant;
    throw std::invalid_argument(std::string("sim params: ") + e.what());
  }
  std::copy(qpos.begin(), qpos.end(), s.d->qpos);
  std::copy(qvel.begin(), qvel.end(), s.d->qvel);
  std::copy(warm.begin(), warm.end(), s.d->qacc_warmstart);
  std::fill(std::begin(s.warning_seen), std::end(s.warning_seen), 0);
  s.refresh_proxies(true);
  mj_forward(s.m, s.d);
}

}  // namespace tabv::sim
