// `tabv run --realtime` reports, for the hover graph (sim -> nmpc -> indi -> sim paced to the wall
// clock), the rates of the NMPC's and INDI's declared loops and the sim clock's lag, in its output
// and in --json. Structure and consistency only: the machine's load decides the figures.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "process.hpp"

namespace tabv::test {
namespace {

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  nlohmann::json j;
  in >> j;
  return j;
}

const nlohmann::json* find_loop(const nlohmann::json& realtime, const std::string& component) {
  for (const auto& l : realtime.at("loops")) {
    if (l.at("component") == component && l.at("loop") == "control") return &l;
  }
  return nullptr;
}

TEST(RunRealtime, HoverReportsTheNmpcAndIndiLoops) {
  isolate_dds();
  const std::string json = "/tmp/tabv_test_realtime_" + std::to_string(getpid()) + ".json";
  const ProcessResult r = run_process({TABV_EXE, "run", std::string(TABV_SOURCE_DIR) + "/config/graphs/hover.yaml",
                                       "--duration", "2", "--realtime", "--json", json},
                                      std::chrono::seconds(120));
  ASSERT_EQ(r.code, 0) << r.out;
  // One verdict line each (which verdict depends on the machine's load).
  EXPECT_EQ(count_lines_with(r.out, "  /nmpc control "), 1) << r.out;
  EXPECT_EQ(count_lines_with(r.out, "  /indi control "), 1) << r.out;
  EXPECT_EQ(count_lines_with(r.out, "  sim clock: behind the wall clock by at most "), 1) << r.out;
  EXPECT_EQ(count_lines_with(r.out, "tabv run: realtime: "), 1) << r.out;

  const nlohmann::json j = read_json(json);
  std::remove(json.c_str());
  ASSERT_TRUE(j.contains("realtime")) << j.dump(2);
  const nlohmann::json& rt = j.at("realtime");
  ASSERT_TRUE(rt.at("applicable").get<bool>()) << rt.dump(2);
  const nlohmann::json* nmpc = find_loop(rt, "/nmpc");
  const nlohmann::json* indi = find_loop(rt, "/indi");
  ASSERT_NE(nmpc, nullptr) << rt.dump(2);
  ASSERT_NE(indi, nullptr) << rt.dump(2);
  EXPECT_DOUBLE_EQ(nmpc->at("nominal_hz").get<double>(), 200.0);
  EXPECT_DOUBLE_EQ(indi->at("nominal_hz").get<double>(), 1000.0);
  for (const nlohmann::json* l : {nmpc, indi}) {
    EXPECT_TRUE(l->at("declared").get<bool>());
    EXPECT_EQ(l->at("clock"), "sim");
    // 2 s of sim time paced to the wall clock: at least one complete 1 s window, and one tick per
    // nominal period of sim time (INDI one per IMU sample, the NMPC one per odometry sample).
    EXPECT_GE(l->at("full_windows").get<int64_t>(), 1) << l->dump(2);
    const double per_sim_second = l->at("nominal_hz").get<double>();
    EXPECT_GE(l->at("executions").get<double>(), 1.9 * per_sim_second) << l->dump(2);
    EXPECT_LE(l->at("executions").get<double>(), 2.1 * per_sim_second) << l->dump(2);
    EXPECT_GE(l->at("worst_lateness_s").get<double>(), l->at("p99_lateness_s").get<double>()) << l->dump(2);
    EXPECT_GE(l->at("p99_lateness_s").get<double>(), 0.0);
    const std::string verdict = l->at("verdict");
    EXPECT_TRUE(verdict == "kept" || verdict == "not_kept") << verdict;
    EXPECT_EQ(verdict == "kept", l->at("reason").get<std::string>().empty()) << l->dump(2);
  }
  // The sim clock advanced once per 1 ms physics step, paced to the wall clock.
  const nlohmann::json& clock = rt.at("sim_clock");
  EXPECT_GE(clock.at("advances").get<int64_t>(), 100) << clock.dump(2);
  EXPECT_GT(clock.at("real_time_factor").get<double>(), 0.0);
  EXPECT_LT(clock.at("real_time_factor").get<double>(), 1.5) << "paced to the wall clock, not faster";
  EXPECT_DOUBLE_EQ(clock.at("max_lag_s").get<double>(), 0.001);  // INDI's period, the shortest declared one
}

TEST(RunRealtime, WithoutRealtimeTheReportIsNotApplicable) {
  isolate_dds();
  const std::string json = "/tmp/tabv_test_no_realtime_" + std::to_string(getpid()) + ".json";
  const ProcessResult r = run_process({TABV_EXE, "run", std::string(TABV_SOURCE_DIR) + "/config/graphs/hover.yaml",
                                       "--duration", "0.5", "--json", json},
                                      std::chrono::seconds(120));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out.find("tabv run: realtime"), std::string::npos) << r.out;
  const nlohmann::json j = read_json(json);
  std::remove(json.c_str());
  EXPECT_EQ(j.at("realtime"), nlohmann::json({{"applicable", false}})) << j.dump(2);
}

}  // namespace
}  // namespace tabv::test
