// The executor and the clock, with real components in one process.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "plugins/probe.hpp"
#include "tabv/runtime/dds.hpp"
#include "tabv/runtime/error.hpp"
#include "tabv/runtime/graph.hpp"
#include "test_util.hpp"

namespace tabv {
namespace {

using namespace std::chrono_literals;

std::unique_ptr<Graph> make_graph(const std::string& text) {
  test::isolate_dds();
  RunOptions opts;
  opts.library_dirs = {test::lib_dir()};
  return std::make_unique<Graph>(parse_graph(text, "g.yaml"), opts);
}

template <class Pred>
bool wait_for(Pred pred, std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    if (pred()) return true;
    std::this_thread::sleep_for(2ms);
  }
  return pred();
}

// A reliable KEEP_ALL writer of Ping on `topic` ("rt/data") of participant pp; waits (5 s at
// most) until a reader matched it, and returns 0 if none did.
dds_entity_t matched_ping_writer(dds_entity_t pp, const char* topic) {
  dds_qos_t* q = QosProfile::reliable().to_dds();
  dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
  const dds_entity_t w =
      dds_create_writer(pp, dds_create_topic(pp, &tabv_msgs_Ping_desc, topic, nullptr, nullptr), q, nullptr);
  dds_delete_qos(q);
  const bool matched = wait_for(
      [&] {
        dds_publication_matched_status_t st{};
        dds_get_publication_matched_status(w, &st);
        return st.current_count > 0;
      },
      5s);
  return matched ? w : 0;
}

TEST(Executor, CallbacksOfOneComponentNeverOverlapAndArriveInOrder) {
  // A 1 kHz talker feeds both inputs of the probe, which also runs a 1 kHz timer; each callback
  // busy-waits 0.2 ms so overlaps would be caught.
  auto g = make_graph(R"(
components:
  - name: talker
    library: tabv_example_talker
    params: {rate_hz: 1000, samples: 8}
  - name: probe
    library: tabv_test_probe
    remap: {in: /ping, in2: /ping}
)");
  auto* probe = static_cast<test::Probe*>(g->component("/probe"));
  ASSERT_NE(probe, nullptr);
  g->start();
  ASSERT_TRUE(wait_for(
      [&] {
        std::lock_guard<std::mutex> lock(probe->mutex);
        return probe->received[0].size() > 200 && probe->received[1].size() > 200;
      },
      10s));
  g->stop();
  EXPECT_EQ(probe->overlaps.load(), 0);
  EXPECT_GT(probe->timer_times_ns.size(), 50u);
  for (int port = 0; port < 2; ++port) {
    const auto& r = probe->received[port];
    for (size_t i = 1; i < r.size(); ++i) ASSERT_GT(r[i], r[i - 1]) << "port " << port << " at " << i;
  }
}

TEST(Executor, SimTimeTimersFireOnSimulatedTime) {
  auto g = make_graph(R"(
clock: sim
components:
  - name: probe
    library: tabv_test_probe
    params: {timer_period_s: 0.01, work_s: 0, required: false}
)");
  auto* probe = static_cast<test::Probe*>(g->component("/probe"));
  SimClock* clock = g->sim_clock();
  ASSERT_NE(clock, nullptr);
  g->start();
  std::this_thread::sleep_for(50ms);
  EXPECT_TRUE(probe->timer_times_ns.empty());  // no sim time yet, no timer
  for (int64_t t = 0; t <= 100'000'000; t += 1'000'000) {
    clock->set(t);
    std::this_thread::sleep_for(1ms);
  }
  std::this_thread::sleep_for(20ms);
  g->stop();
  const auto& times = probe->timer_times_ns;
  ASSERT_GE(times.size(), 7u);
  ASSERT_LE(times.size(), 10u);
  // The k-th call (from 1) comes at the earliest k periods of sim time in. The times are the clock
  // when the callback ran, which a slow executor (a sanitizer, a loaded machine) reads later than
  // the tick that was due, so the gaps between calls may be shorter than a period: not checked.
  for (size_t i = 0; i < times.size(); ++i) EXPECT_GE(times[i], static_cast<int64_t>(i + 1) * 10'000'000) << i;
  for (size_t i = 1; i < times.size(); ++i) EXPECT_GT(times[i], times[i - 1]) << i;
}

TEST(Executor, ClockTopicDrivesSimTime) {
  auto g =
      make_graph("clock: sim\ncomponents:\n  - {name: probe, library: tabv_test_probe, params: {required: false}}\n");
  g->start();
  dds_entity_t pp = dds::create_participant(g->domain(), "/test_clock_pub", dds::kUserDataTool);
  dds_entity_t tp = dds_create_topic(pp, &tabv_msgs_Clock_desc, "rt/clock", nullptr, nullptr);
  dds_qos_t* q = QosProfile::reliable().to_dds();
  dds_entity_t wr = dds_create_writer(pp, tp, q, nullptr);
  dds_delete_qos(q);
  ASSERT_GT(wr, 0);
  tabv_msgs_Clock msg{5'000'000'000};
  ASSERT_TRUE(wait_for(
      [&] {
        dds_write(wr, &msg);
        return g->sim_clock()->now_ns() == 5'000'000'000;
      },
      5s));
  msg.now_ns = 1;  // older: ignored
  dds_write(wr, &msg);
  std::this_thread::sleep_for(50ms);
  EXPECT_EQ(g->sim_clock()->now_ns(), 5'000'000'000);
  dds_delete(pp);
}

TEST(Executor, StopsWithinOneSecondEvenWithLongTimers) {
  auto g = make_graph(R"(
components:
  - name: probe
    library: tabv_test_probe
    params: {timer_period_s: 10, required: false}
  - name: talker
    library: tabv_example_talker
    params: {rate_hz: 0.1}
)");
  g->start();
  std::this_thread::sleep_for(100ms);
  const auto t0 = std::chrono::steady_clock::now();
  g.reset();  // stop, destroy components, delete entities, unload libraries
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 1s);
}

TEST(Executor, PortsAreResolvedRemappedAndTyped) {
  auto g = make_graph(R"(
components:
  - name: talker
    namespace: /demo
    library: tabv_example_talker
  - name: probe
    namespace: /demo
    library: tabv_test_probe
    remap: {in: ping, in2: /elsewhere}
    params: {required: false}
)");
  const auto& tp = g->ports("/demo/talker");
  ASSERT_EQ(tp.size(), 1u);
  EXPECT_EQ(tp[0].topic, "/demo/ping");
  EXPECT_EQ(tp[0].type_name, "tabv::msgs::Ping");
  std::map<std::string, std::string> topics;
  for (const auto& p : g->ports("/demo/probe")) topics[p.port] = p.topic;
  EXPECT_EQ(topics.at("in"), "/demo/ping");
  EXPECT_EQ(topics.at("in2"), "/elsewhere");
  EXPECT_EQ(topics.at("data"), "/demo/data");
  EXPECT_THROW(g->ports("/nobody"), Error);
}

TEST(Executor, WallTimersRunWhileSimTimeStands) {
  auto g = make_graph(R"(
clock: sim
components:
  - name: probe
    library: tabv_test_probe
    params: {timer_period_s: 0.01, wall_timer_period_s: 0.01, work_s: 0, required: false}
)");
  auto* probe = static_cast<test::Probe*>(g->component("/probe"));
  g->start();
  std::this_thread::sleep_for(300ms);
  g->stop();
  EXPECT_GE(probe->wall_timer_calls.load(), 10);
  EXPECT_TRUE(probe->timer_times_ns.empty());
}

// The probe's "trigger" callback polls "data" first. The test writes data k, then trigger k, while
// the probe is kept busy by a slow timer so that samples pile up; with poll() a trigger never sees
// older data than its own k, although the executor may serve the trigger reader first.
void run_poll_case(bool use_poll, int* mismatches, int* pairs) {
  auto g = make_graph(std::string(R"(
components:
  - name: probe
    library: tabv_test_probe
    params: {required: false, work_s: 0.002, timer_period_s: 0.001, poll: )") +
                      (use_poll ? "true" : "false") + "}\n");
  auto* probe = static_cast<test::Probe*>(g->component("/probe"));
  dds_entity_t pp = dds::create_participant(g->domain(), "/test_poll_pub", dds::kUserDataTool);
  const dds_entity_t data_w = matched_ping_writer(pp, "rt/data");
  const dds_entity_t trig_w = matched_ping_writer(pp, "rt/trigger");
  ASSERT_GT(data_w, 0);
  ASSERT_GT(trig_w, 0);
  g->start();
  tabv_msgs_Ping msg{};
  for (int k = 0; k < 200; ++k) {
    msg.seq = static_cast<uint64_t>(k);
    dds_write(data_w, &msg);
    dds_write(trig_w, &msg);
    std::this_thread::sleep_for(std::chrono::microseconds(300));
  }
  wait_for(
      [&] {
        std::lock_guard<std::mutex> l(probe->mutex);
        return probe->trigger_pairs.size() >= 200;
      },
      5s);
  g->stop();
  *pairs = static_cast<int>(probe->trigger_pairs.size());
  *mismatches = 0;
  for (const auto& [t, d] : probe->trigger_pairs) *mismatches += d < t ? 1 : 0;
  dds_delete(pp);
}

// An input with SubscribeOptions::wake false is never served by the executor: only poll() takes it
// (here the "trigger" callback's).
TEST(Executor, AnInputThatDoesNotWakeIsTakenByPollOnly) {
  auto g = make_graph(R"(
components:
  - name: probe
    library: tabv_test_probe
    params: {required: false, work_s: 0, timer_period_s: 0.001, data_wakes: false}
)");
  auto* probe = static_cast<test::Probe*>(g->component("/probe"));
  dds_entity_t pp = dds::create_participant(g->domain(), "/test_nowake_pub", dds::kUserDataTool);
  const dds_entity_t data_w = matched_ping_writer(pp, "rt/data");
  const dds_entity_t trig_w = matched_ping_writer(pp, "rt/trigger");
  ASSERT_GT(data_w, 0);
  ASSERT_GT(trig_w, 0);
  g->start();
  tabv_msgs_Ping msg{};
  for (int k = 0; k < 5; ++k) {
    msg.seq = static_cast<uint64_t>(k);
    dds_write(data_w, &msg);
  }
  std::this_thread::sleep_for(200ms);  // the executor runs its 1 ms timer meanwhile
  EXPECT_EQ(probe->data_calls.load(), 0);
  msg.seq = 7;
  dds_write(trig_w, &msg);
  EXPECT_TRUE(wait_for(
      [&] {
        std::lock_guard<std::mutex> l(probe->mutex);
        return !probe->trigger_pairs.empty();
      },
      5s));
  g->stop();
  EXPECT_EQ(probe->data_calls.load(), 5);
  ASSERT_EQ(probe->trigger_pairs.size(), 1u);
  EXPECT_EQ(probe->trigger_pairs[0], std::make_pair(int64_t{7}, int64_t{4}));
  dds_delete(pp);
}

// A filtered input (SubscribeOptions::filter) never sees the samples the filter refuses, neither
// through the executor nor through poll().
TEST(Executor, AFilteredInputDropsTheSamplesItsFilterRefuses) {
  auto g = make_graph(R"(
components:
  - name: probe
    library: tabv_test_probe
    params: {required: false, work_s: 0, timer_period_s: 0.001, data_even_only: true}
)");
  auto* probe = static_cast<test::Probe*>(g->component("/probe"));
  dds_entity_t pp = dds::create_participant(g->domain(), "/test_filter_pub", dds::kUserDataTool);
  const dds_entity_t data_w = matched_ping_writer(pp, "rt/data");
  ASSERT_GT(data_w, 0);
  g->start();
  tabv_msgs_Ping msg{};
  for (int k = 0; k < 10; ++k) {
    msg.seq = static_cast<uint64_t>(k);
    dds_write(data_w, &msg);
  }
  EXPECT_TRUE(wait_for([&] { return probe->data_calls.load() >= 5; }, 5s));
  std::this_thread::sleep_for(100ms);
  g->stop();
  EXPECT_EQ(probe->data_calls.load(), 5);
  EXPECT_EQ(probe->last_data_seq, 8);
  dds_delete(pp);
}

TEST(Executor, PollDeliversNewestInputFirst) {
  int mismatches = -1, pairs = 0;
  run_poll_case(true, &mismatches, &pairs);
  EXPECT_GE(pairs, 100);  // keep-last 10 readers may drop some while the probe is busy
  EXPECT_EQ(mismatches, 0);
}

}  // namespace
}  // namespace tabv
