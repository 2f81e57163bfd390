// Short versions of the paper's control benchmarks in the full simulator (direct back-end), with
// looser bounds than the issue's acceptance on the full runs: the 2-D lemniscate for one lap at the
// limits (2 lobes) with both controllers and with the plant mismatch, the 3-D lemniscate with one
// takeoff and one landing (3 lobes), determinism per seed, and the metrics on hand-made records.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "tabv/baseline/bench/control_bench.hpp"
#include "tabv/baseline/bench/report.hpp"

namespace tabv::baseline::bench {
namespace {

struct Outcome {
  RunConfig config;
  BenchCase bench_case;
  RunRecord record;
  Metrics metrics;
};

Outcome RunShort(CaseId id, ControllerId controller, std::uint64_t seed, const Mismatch& mismatch = Mismatch()) {
  Outcome o;
  o.config = MakeRunConfig(id, controller);
  o.config.seed = seed;
  o.config.mismatch = mismatch;
  o.config.lobes = id == CaseId::kLemniscate2d ? 2 : 3;
  o.config.tail_s = 0.5;
  o.bench_case = MakeCase(o.config);
  o.record = RunDirect(o.config, o.bench_case);
  o.metrics = ComputeMetrics(o.record, o.config, o.bench_case);
  return o;
}

void ExpectSane(const Outcome& o) {
  EXPECT_FALSE(o.metrics.crashed) << o.metrics.crash_reason;
  EXPECT_GT(o.metrics.samples, 1000);
  EXPECT_EQ(o.record.sim_commands_clamped, 0);
  EXPECT_GT(o.metrics.solve_ms.median, 0.0);
  EXPECT_GE(o.metrics.solve_ms.p99, o.metrics.solve_ms.median);
}

TEST(BenchControl, Lemniscate2dNmpcBeatsTheCascadedBaseline) {
  const Outcome nmpc = RunShort(CaseId::kLemniscate2d, ControllerId::kNmpc, 11);
  const Outcome casc = RunShort(CaseId::kLemniscate2d, ControllerId::kCascaded, 11);
  ExpectSane(nmpc);
  ExpectSane(casc);
  EXPECT_LT(nmpc.metrics.rmse_m, 0.11);
  EXPECT_LT(nmpc.metrics.max_error_m, 0.2);
  EXPECT_GE(casc.metrics.rmse_m, 1.5 * nmpc.metrics.rmse_m)
      << "nmpc " << nmpc.metrics.rmse_m << " m, cascaded " << casc.metrics.rmse_m << " m";
  for (const Outcome* o : {&nmpc, &casc}) {
    EXPECT_EQ(o->metrics.mode_switches, 0);  // never leaves the ground
    EXPECT_LT(o->metrics.lateral_slip_max_mps, 0.1);
  }
  EXPECT_EQ(nmpc.record.fallback_ticks, 0);
}

TEST(BenchControl, Lemniscate2dNmpcWithPlantMismatch) {
  Mismatch m;
  m.mass_scale = 1.1;
  m.com_offset_B_m.x() = 0.01;
  m.motor_tau_scale = 1.5;
  const Outcome o = RunShort(CaseId::kLemniscate2d, ControllerId::kNmpc, 12, m);
  ExpectSane(o);
  EXPECT_LT(o.metrics.rmse_m, 0.11);
  EXPECT_EQ(o.metrics.mode_switches, 0);
}

TEST(BenchControl, Lemniscate3dNmpcTakesOffAndLandsSmoothly) {
  const Outcome o = RunShort(CaseId::kLemniscate3d, ControllerId::kNmpc, 13);
  ExpectSane(o);
  EXPECT_LT(o.metrics.rmse_m, 0.12);
  EXPECT_LT(o.metrics.max_error_m, 0.25);
  EXPECT_EQ(o.metrics.mode_switches, 2);  // one takeoff, one landing, no bounce
  EXPECT_LT(o.metrics.landing_bounce_m, 0.03);
  EXPECT_GT(o.metrics.touchdown_thrust_max_mg, 0.3);  // the window saw the thrust at all
  EXPECT_LT(o.metrics.touchdown_thrust_max_mg, 1.6);
  EXPECT_LT(o.metrics.lateral_slip_max_mps, 0.2);
  // It flew: the highest recorded point is near the reference's 1 m climb.
  double z_max = 0.0;
  for (const Eigen::Vector3d& p : o.record.p_W) z_max = std::max(z_max, p.z());
  EXPECT_NEAR(z_max, o.config.vehicle.contact_height_m() + 1.0, 0.1);
}

TEST(BenchControl, Lemniscate3dCascadedCompletesWithItsHardSwitches) {
  const Outcome o = RunShort(CaseId::kLemniscate3d, ControllerId::kCascaded, 13);
  ExpectSane(o);
  EXPECT_EQ(o.record.controller_mode_switches, 2);
  EXPECT_GE(o.metrics.mode_switches, 2);
  EXPECT_LT(o.metrics.rmse_m, 0.5);
}

TEST(BenchControl, DirectBackEndIsDeterministicPerSeed) {
  auto run = [](std::uint64_t seed) {
    RunConfig c = MakeRunConfig(CaseId::kLemniscate2d, ControllerId::kNmpc);
    c.seed = seed;
    c.lobes = 2;
    c.trajectory_limit_s = 4.0;
    const BenchCase bc = MakeCase(c);
    return RunDirect(c, bc);
  };
  const RunRecord a = run(5), b = run(5), c = run(6);
  ASSERT_EQ(a.p_W.size(), b.p_W.size());
  ASSERT_EQ(a.p_W.size(), c.p_W.size());
  bool differs = false;
  for (size_t i = 0; i < a.p_W.size(); ++i) {
    ASSERT_EQ(a.p_W[i], b.p_W[i]) << "sample " << i;
    ASSERT_EQ(a.thrust_cmd_max_N[i], b.thrust_cmd_max_N[i]) << "sample " << i;
    if (a.p_W[i] != c.p_W[i]) differs = true;
  }
  EXPECT_TRUE(differs) << "another seed must give other noise";
}

TEST(BenchControl, GraphBackEndRunsTheSameLoopAsTheDirectOne) {
  ASSERT_TRUE(GraphBackendAvailable()) << "build the component libraries (bench_control depends on them)";
  for (ControllerId controller : {ControllerId::kNmpc, ControllerId::kCascaded}) {
    RunConfig c = MakeRunConfig(CaseId::kLemniscate2d, controller);
    c.seed = 21;
    c.lobes = 2;
    c.trajectory_limit_s = 8.0;
    const BenchCase bc = MakeCase(c);
    const RunRecord direct = RunDirect(c, bc);
    c.backend = Backend::kGraph;
    const RunRecord graph = bench::Run(c, bc);
    const Metrics md = ComputeMetrics(direct, c, bc);
    const Metrics mg = ComputeMetrics(graph, c, bc);
    EXPECT_FALSE(mg.crashed) << mg.crash_reason;
    EXPECT_EQ(mg.samples, md.samples);
    // Same plant, noise streams and controllers; both record the true state.
    EXPECT_NEAR(mg.rmse_m, md.rmse_m, 0.002 + 0.1 * md.rmse_m) << ToString(controller);
    EXPECT_EQ(mg.mode_switches, 0);
    // One status per control tick from the trajectory's start: 8 s at 200 Hz.
    EXPECT_GE(graph.solve_ms.size(), 1595u);
    EXPECT_GT(mg.solve_ms.median, 0.0);
  }
}

// --- the metrics on hand-made records ----------------------------------------------------------

RunRecord Synthetic(int n, double dt) {
  RunRecord r;
  for (int i = 0; i < n; ++i) {
    r.t_s.push_back(i * dt);
    r.traj_t_s.push_back(i * dt);
    r.p_W.emplace_back(0.0, 0.0, 0.12);
    r.p_ref_W.emplace_back(0.0, 0.0, 0.12);
    r.on_ground.push_back(1);
    r.ref_aerial.push_back(0);
    r.lateral_speed_mps.push_back(0.0);
    r.thrust_cmd_max_N.push_back(4.0);
    r.solve_ms.push_back(0.1 * (i % 10));
  }
  return r;
}

TEST(BenchMetrics, RmseIsPaperEquation38OverTheEvaluatedSpan) {
  RunConfig c = MakeRunConfig(CaseId::kLemniscate2d, ControllerId::kNmpc);
  BenchCase bc;
  bc.evaluated_duration_s = 1.0;
  RunRecord r = Synthetic(400, 0.005);  // 2 s of samples; only [0, 1] s count
  for (size_t i = 0; i < r.t_s.size(); ++i) {
    r.p_W[i].x() += (i % 2 == 0) ? 0.3 : 0.4;  // errors 0.3, 0.4 alternating
    if (r.traj_t_s[i] > 1.0) r.p_W[i].x() += 10.0;
  }
  const Metrics m = ComputeMetrics(r, c, bc);
  EXPECT_EQ(m.samples, 201);
  // sqrt((101 * 0.09 + 100 * 0.16) / 201)
  EXPECT_NEAR(m.rmse_m, std::sqrt((101 * 0.09 + 100 * 0.16) / 201.0), 1e-12);
  EXPECT_NEAR(m.max_error_m, 0.4, 1e-12);
  EXPECT_NEAR(m.solve_ms.median, 0.45, 1e-12);
  EXPECT_NEAR(m.solve_ms.p99, 0.9, 1e-12);
}

TEST(BenchMetrics, ModeSwitchesIgnoreContactFlickerAndTouchdownsAreFound) {
  RunConfig c = MakeRunConfig(CaseId::kLemniscate3d, ControllerId::kNmpc);
  const double mg = c.vehicle.hover_thrust_N();
  BenchCase bc;
  bc.evaluated_duration_s = 10.0;
  RunRecord r = Synthetic(2000, 0.005);  // 10 s
  // Airborne 2 s .. 6 s, a 5 ms contact flicker at 4 s, and a 15 mm hop after the touchdown.
  for (size_t i = 0; i < r.t_s.size(); ++i) {
    const double t = r.t_s[i];
    if (t >= 2.0 && t < 6.0) {
      r.on_ground[i] = 0;
      r.p_W[i].z() = 0.5;
    }
    if (std::abs(t - 4.0) < 1e-9) r.on_ground[i] = 1;
    if (t >= 6.2 && t < 6.3) r.p_W[i].z() = 0.135;
    if (std::abs(t - 6.1) < 1e-9) r.thrust_cmd_max_N[i] = 1.3 * mg;
    if (std::abs(t - 7.0) < 1e-9) r.thrust_cmd_max_N[i] = 3.0 * mg;  // outside the touchdown window
    if (r.on_ground[i]) r.lateral_speed_mps[i] = 0.01 * t;
    if (t > 3.0 && t < 3.5) r.lateral_speed_mps[i] = 5.0;  // in the air: not slip
  }
  const Metrics m = ComputeMetrics(r, c, bc);
  EXPECT_EQ(m.mode_switches, 2);
  EXPECT_NEAR(m.landing_bounce_m, 0.015, 1e-12);
  EXPECT_NEAR(m.touchdown_thrust_max_mg, 1.3, 1e-12);
  EXPECT_NEAR(m.lateral_slip_max_mps, 0.01 * r.t_s.back(), 1e-12);
}

TEST(BenchMetrics, MismatchTextAndBadValues) {
  const Mismatch m = ParseMismatch("mass=1.1,com_m=0.01,motor_tau=1.5");
  EXPECT_DOUBLE_EQ(m.mass_scale, 1.1);
  EXPECT_DOUBLE_EQ(m.com_offset_B_m.x(), 0.01);
  EXPECT_DOUBLE_EQ(m.motor_tau_scale, 1.5);
  EXPECT_TRUE(m.any());
  EXPECT_EQ(m.ToString(), "mass=1.1,com_x_m=0.01,motor_tau=1.5");
  EXPECT_FALSE(ParseMismatch("").any());
  EXPECT_EQ(ParseMismatch("none").ToString(), "none");
  for (const char* bad : {"mass", "mass=abc", "mass=-1", "foo=1", "com_m=0.5", "motor_tau=0", "mass=1.1x"}) {
    EXPECT_THROW(ParseMismatch(bad), std::invalid_argument) << bad;
  }
  try {
    ParseMismatch("mass=1,wind=3");
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("wind"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ParseCase("circle"), std::invalid_argument);
  EXPECT_THROW(ParseController("pid"), std::invalid_argument);
  EXPECT_THROW(ParseBackend("ros"), std::invalid_argument);
  EXPECT_EQ(ParseCase("lemniscate3d"), CaseId::kLemniscate3d);
}

TEST(BenchReport, JsonHasTheIssuesFieldsAndTheSvgIsComplete) {
  RunConfig c = MakeRunConfig(CaseId::kLemniscate3d, ControllerId::kCascaded);
  c.lobes = 3;
  const BenchCase bc = MakeCase(c);
  RunRecord r = Synthetic(100, 0.005);
  const Metrics m = ComputeMetrics(r, c, bc);
  const nlohmann::json j = RunToJson(c, bc, r, m);
  for (const char* key : {"rmse_m", "max_error_m", "lateral_slip_max_mps", "mode_switches", "crashed", "solve_ms"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_TRUE(j["solve_ms"].contains("median"));
  EXPECT_TRUE(j["solve_ms"].contains("p99"));
  EXPECT_EQ(j["case"], "lemniscate3d");
  EXPECT_EQ(j["controller"], "cascaded");
  const std::string svg = RunToSvg(c, bc, r, m);
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("<svg xmlns=\"http://www.w3.org/2000/svg\""), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_NE(svg.find("height z"), std::string::npos);  // the 3-D case has the height panel
  EXPECT_EQ(svg.find("nan"), std::string::npos);
  const std::string table = MetricsTable(CaseId::kLemniscate2d, &m, nullptr);
  EXPECT_NE(table.find("metric"), std::string::npos);
  EXPECT_NE(table.find("0.11 / 0.25"), std::string::npos);
}

}  // namespace
}  // namespace tabv::baseline::bench
