// The whole control loop through DDS, in one process: sim -> nmpc -> indi -> sim in sim-time
// lockstep. On config/graphs/hover.yaml: it holds the hover and two runs with the same seed give the
// same trajectory. On the realistic plant without a trajectory: the vehicle stands still (the NMPC's
// HoldReference) and the same seed gives the same trajectory (INDI's lockstep under odometry latency).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "process.hpp"
#include "tabv/runtime/dds.hpp"
#include "tabv/runtime/graph.hpp"

namespace tabv::test {
namespace {

using namespace std::chrono_literals;

struct OdomSample {
  int64_t stamp_ns;
  double x, y, z;
  double tilt_rad;  // angle between z_B and z_W
  bool operator==(const OdomSample& o) const { return stamp_ns == o.stamp_ns && x == o.x && y == o.y && z == o.z; }
};

// Runs a graph until sim time `until_s` and returns the samples of the Odometry topic `topic`.
std::vector<OdomSample> run_graph(GraphSpec spec, double until_s, uint64_t seed, const char* topic = "rt/odom") {
  isolate_dds();
  RunOptions opts;
  opts.seed = seed;
  opts.check_unconnected = false;  // the reduced test graphs leave some inputs open
  opts.library_dirs = {std::string(TABV_BINARY_DIR) + "/lib"};
  const dds_domainid_t domain = dds::resolve_domain_id(std::nullopt, spec.domain_id);
  dds_entity_t pp = dds::create_participant(domain, "/test_recorder", dds::kUserDataTool);
  dds_entity_t tp = dds_create_topic(pp, &tabv_msgs_Odometry_desc, topic, nullptr, nullptr);
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
  dds_entity_t rd = dds_create_reader(pp, tp, q, nullptr);
  dds_delete_qos(q);
  std::vector<OdomSample> out;
  {
    Graph g(std::move(spec), opts);
    for (int i = 0; i < 500; ++i) {  // the recorder must match before the simulator starts
      dds_subscription_matched_status_t st{};
      dds_get_subscription_matched_status(rd, &st);
      if (st.current_count > 0) break;
      std::this_thread::sleep_for(5ms);
    }
    g.start();
    const auto deadline = std::chrono::steady_clock::now() + 60s;
    bool done = false;
    while (!done && std::chrono::steady_clock::now() < deadline) {
      void* samples[64] = {nullptr};
      dds_sample_info_t infos[64];
      const int n = dds_take(rd, samples, infos, 64, 64);
      for (int i = 0; i < n; ++i) {
        if (!infos[i].valid_data) continue;
        const auto* m = static_cast<const tabv_msgs_Odometry*>(samples[i]);
        if (m->header.stamp_ns > static_cast<int64_t>(until_s * 1e9)) {
          done = true;
          continue;
        }
        // z_W . z_B = R_22 = 1 - 2 (q_x^2 + q_y^2) for a unit quaternion.
        const double c = 1.0 - 2.0 * (m->q_WB.x * m->q_WB.x + m->q_WB.y * m->q_WB.y);
        out.push_back({m->header.stamp_ns, m->p_W.x, m->p_W.y, m->p_W.z, std::acos(std::clamp(c, -1.0, 1.0))});
      }
      if (n > 0) dds_return_loan(rd, samples, n);
      if (n <= 0) std::this_thread::sleep_for(1ms);
    }
    EXPECT_EQ(g.run_failures(), std::vector<std::string>{}) << "a lockstep timeout: the run is not repeatable";
  }
  dds_delete(pp);
  return out;
}

std::vector<OdomSample> run_hover(double until_s, uint64_t seed) {
  return run_graph(load_graph_file(std::string(TABV_SOURCE_DIR) + "/config/graphs/hover.yaml"), until_s, seed);
}

TEST(ClosedLoop, HoverHoldsThroughTheWholeGraph) {
  const auto odom = run_hover(3.0, 1);
  ASSERT_GE(odom.size(), 590u);  // 200 Hz for 3 s
  for (size_t i = 1; i < odom.size(); ++i) ASSERT_EQ(odom[i].stamp_ns - odom[i - 1].stamp_ns, 5'000'000);
  for (const auto& s : odom) {
    EXPECT_NEAR(s.z, 1.0, 0.02) << "at " << s.stamp_ns * 1e-9 << " s";
    EXPECT_NEAR(s.x, 0.0, 0.02);
    EXPECT_NEAR(s.y, 0.0, 0.02);
  }
}

TEST(ClosedLoop, SameSeedSameTrajectory) {
  const auto a = run_hover(2.0, 7);
  const auto b = run_hover(2.0, 7);
  ASSERT_GE(a.size(), 390u);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << "sample " << i;
}

// Before any trajectory the NMPC holds the first measured pose (HoldReference). On the realistic
// plant the centre of mass is 1-2 cm off the axle, so a vehicle idling on its two passive wheels
// tips over; the second run, with the hold switched off, checks that this plant really does (so
// that the first can fail).
std::vector<OdomSample> run_idle_on_realistic_plant(bool hold, uint64_t seed) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("tabv_idle_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "sim.yaml") << "plant: realistic\ndepth: {enabled: false}\n";
  const std::string graph = std::string(R"(
clock: sim
components:
  - name: sim
    library: tabv_sim_component
    params: {wait_control_command: true, lockstep_timeout_s: 2.0, sim_file: )") +
                            (dir / "sim.yaml").string() + R"(}
  - name: nmpc
    library: tabv_nmpc_component
    params: {hold_before_first_trajectory: )" +
                            (hold ? "true" : "false") + R"(}
  - name: indi
    library: tabv_indi_component
    params: {lockstep_control_period_s: 0.005, lockstep_timeout_s: 2.0, lockstep_odometry_latency_s: 0.01}
)";
  auto samples = run_graph(parse_graph(graph, "<test>"), 3.0, seed, "rt/sim/ground_truth");
  std::filesystem::remove_all(dir);
  return samples;
}

TEST(ClosedLoop, RealisticVehicleStandsStillBeforeTheFirstTrajectory) {
  for (uint64_t seed : {1u, 2u}) {
    const auto held = run_idle_on_realistic_plant(true, seed);
    ASSERT_GE(held.size(), 590u) << "seed " << seed;  // with the 200 Hz odometry for 3 s
    double max_tilt = 0.0, max_drift = 0.0;
    for (const auto& s : held) {
      max_tilt = std::max(max_tilt, s.tilt_rad);
      max_drift = std::max(max_drift, std::hypot(s.x - held.front().x, s.y - held.front().y));
    }
    // Measured: 0.019 / 0.080 rad and 1.0 / 3.4 mm (seeds 1, 2); bounds at 2-3 times the worst.
    EXPECT_LT(max_tilt, 0.16) << "seed " << seed;
    EXPECT_LT(max_drift, 0.01) << "seed " << seed;
    std::printf("seed %llu held: max tilt %.4f rad, max drift %.4f m\n", static_cast<unsigned long long>(seed),
                max_tilt, max_drift);
    const auto idle = run_idle_on_realistic_plant(false, seed);
    double idle_tilt = 0.0;
    for (const auto& s : idle) idle_tilt = std::max(idle_tilt, s.tilt_rad);
    std::printf("seed %llu idle: max tilt %.4f rad\n", static_cast<unsigned long long>(seed), idle_tilt);
    // Measured 0.22 / 0.54 rad: the centre of mass lies below the axle in seed 1 (the vehicle leans to
    // rest), above it in seed 2 (it tips until the rotors hit the floor).
    EXPECT_GT(idle_tilt, 2.0 * std::max(max_tilt, 0.05))
        << "seed " << seed << ": the idle vehicle no longer tips; the test cannot fail";
  }
}

// Lockstep repeatability on the realistic plant (odometry and command latency, vibration, seeded
// plant errors): the same seed gives the same trajectory. It failed within 0.1 s while INDI took
// any control command up to its IMU stamp: with odometry latency the NMPC's answer to the state
// delivered with an IMU sample raced that sample's answer.
TEST(ClosedLoop, RealisticPlantSameSeedSameTrajectory) {
  const auto a = run_idle_on_realistic_plant(true, 3);
  const auto b = run_idle_on_realistic_plant(true, 3);
  ASSERT_GE(a.size(), 590u);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i)
    ASSERT_EQ(a[i], b[i]) << "sample " << i << " at " << a[i].stamp_ns * 1e-9 << " s";
}

}  // namespace
}  // namespace tabv::test

namespace tabv::test {
namespace {

// A NaN rotor command sent over DDS to the simulator component is rejected with a status naming the
// rotor ("rotor_thrust_cmd rejected: thrust_N[0] = nan is not finite")
// and never reaches the physics: the state stays finite.
TEST(SimComponent, RejectsNanRotorCommandsWithAStatus) {
  isolate_dds();
  GraphSpec spec = parse_graph(R"(
clock: sim
components:
  - name: sim
    library: tabv_sim_component
    params: {start_hovering: true, start_z_m: 1.0, lockstep: false, startup_wait_s: 0.1}
)",
                               "<test>");
  RunOptions opts;
  opts.library_dirs = {std::string(TABV_BINARY_DIR) + "/lib"};
  opts.realtime = true;  // paced, so that the test's commands arrive while it runs
  const dds_domainid_t domain = dds::resolve_domain_id(std::nullopt, std::nullopt);
  dds_entity_t pp = dds::create_participant(domain, "/test_bad_commands", dds::kUserDataTool);
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
  dds_entity_t status_rd = dds_create_reader(
      pp, dds_create_topic(pp, &tabv_msgs_Status_desc, "rt/sim/status", nullptr, nullptr), q, nullptr);
  dds_entity_t odom_rd =
      dds_create_reader(pp, dds_create_topic(pp, &tabv_msgs_Odometry_desc, "rt/odom", nullptr, nullptr), q, nullptr);
  dds_entity_t cmd_wr = dds_create_writer(
      pp, dds_create_topic(pp, &tabv_msgs_RotorThrustCommand_desc, "rt/rotor_thrust_cmd", nullptr, nullptr), q,
      nullptr);
  dds_delete_qos(q);
  Graph g(std::move(spec), opts);
  g.start();
  std::this_thread::sleep_for(300ms);
  tabv_msgs_RotorThrustCommand cmd{};
  for (int i = 0; i < 4; ++i) cmd.thrust_N[i] = std::nan("");
  cmd.header.stamp_ns = 1;  // newer than none, and not after the simulator's time (that is refused first)
  dds_write(cmd_wr, &cmd);
  bool rejected = false, all_finite = true;
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (!rejected && std::chrono::steady_clock::now() < deadline) {
    void* samples[16] = {nullptr};
    dds_sample_info_t infos[16];
    const int n = dds_take(status_rd, samples, infos, 16, 16);
    for (int i = 0; i < n; ++i) {
      const auto* s = static_cast<const tabv_msgs_Status*>(samples[i]);
      if (infos[i].valid_data &&
          std::string(s->message).find("rotor_thrust_cmd rejected: thrust_N[0]") != std::string::npos) {
        rejected = s->level == tabv_msgs_STATUS_WARN;
      }
    }
    if (n > 0) dds_return_loan(status_rd, samples, n);
    std::this_thread::sleep_for(10ms);
  }
  std::this_thread::sleep_for(200ms);
  void* samples[256] = {nullptr};
  dds_sample_info_t infos[256];
  const int n = dds_take(odom_rd, samples, infos, 256, 256);
  for (int i = 0; i < n; ++i) {
    const auto* o = static_cast<const tabv_msgs_Odometry*>(samples[i]);
    all_finite = all_finite && std::isfinite(o->p_W.z) && std::isfinite(o->v_W.z) && std::isfinite(o->q_WB.w);
  }
  if (n > 0) dds_return_loan(odom_rd, samples, n);
  g.stop();
  dds_delete(pp);
  EXPECT_TRUE(rejected) << "no 'rotor command rejected' warning on /sim/status";
  EXPECT_GT(n, 10);
  EXPECT_TRUE(all_finite);
}

}  // namespace
}  // namespace tabv::test
