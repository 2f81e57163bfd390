// A publisher in a separate process for tabv_introspect_commands_test: a component participant
// "/remote_talker" writing tabv_msgs_Ping on a topic at a rate, so that the tool must resolve the
// type over the network (type lookup) as it does against a real `tabv run`.
//   tabv_introspect_test_publisher TOPIC RATE_HZ SECONDS [best_effort] [count] [odometry]
// (best effort: a burst that a slow reader loses, for the loss reports of tabv bag record and
// topic echo; a rate above 1 MHz writes without pausing; count: seq is 0, 1, 2, ... instead of
// always 9, so that a reader can tell whether it missed one; odometry: a tabv_msgs_Odometry instead,
// p_W = (1.25, -2.5, 0.75 + 0.001 k), q_WB = (0.5, 0.5, -0.5, 0.5), stamp 2.5 s + k ms for the k-th)
// Domain and discovery tag come from TABV_DOMAIN_ID / TABV_DDS_TAG. Exits after SECONDS (bounded
// even if the test that started it dies) or on SIGTERM.
#include <dds/dds.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>

#include "tabv/msgs.hpp"
#include "tabv/runtime/dds.hpp"
#include "tabv/runtime/error.hpp"

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_signal(int /*signal*/) { g_stop = 1; }
}  // namespace

int main(int argc, char** argv) {
  bool best_effort = false;
  bool count = false;
  bool odometry = false;
  for (int i = 4; i < argc; ++i) {
    best_effort = best_effort || std::strcmp(argv[i], "best_effort") == 0;
    count = count || std::strcmp(argv[i], "count") == 0;
    odometry = odometry || std::strcmp(argv[i], "odometry") == 0;
  }
  if (argc < 4 || argc - 4 != int{best_effort} + int{count} + int{odometry}) {
    std::fprintf(stderr, "usage: %s TOPIC RATE_HZ SECONDS [best_effort] [count] [odometry]\n", argv[0]);
    return 2;
  }
  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);
  const std::string topic = argv[1];
  const double rate_hz = std::atof(argv[2]);
  const double seconds = std::atof(argv[3]);
  if (rate_hz <= 0.0 || seconds <= 0.0) {
    std::fprintf(stderr, "RATE_HZ and SECONDS must be positive\n");
    return 2;
  }
  try {
    const dds_domainid_t domain = tabv::dds::resolve_domain_id(std::nullopt, std::nullopt);
    const dds_entity_t pp = tabv::dds::create_participant(domain, "/remote_talker", tabv::dds::kUserDataComponent);
    const dds_entity_t tp =
        tabv::dds_check(dds_create_topic(pp, odometry ? &tabv_msgs_Odometry_desc : &tabv_msgs_Ping_desc,
                                         tabv::dds::to_dds_topic_name(topic).c_str(), nullptr, nullptr),
                        "create topic");
    dds_qos_t* qos = dds_create_qos();
    dds_qset_reliability(qos, best_effort ? DDS_RELIABILITY_BEST_EFFORT : DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 10);
    dds_qset_entity_name(qos, "/remote_talker/ping");
    const char* ud = "node=/remote_talker;";
    dds_qset_userdata(qos, ud, std::strlen(ud));
    const dds_entity_t wr = tabv::dds_check(dds_create_writer(pp, tp, qos, nullptr), "create writer");
    dds_delete_qos(qos);

    double samples[3] = {0.5, 1.5, 2.5};
    tabv_msgs_Ping msg{};
    msg.header.stamp_ns = 77;
    msg.header.frame_id = const_cast<char*>("remote");
    msg.seq = count ? 0 : 9;
    msg.position = {1.0, 2.0, 3.0};
    msg.samples._length = msg.samples._maximum = 3;
    msg.samples._buffer = samples;
    msg.samples._release = false;
    msg.text = const_cast<char*>("from another process");
    tabv_msgs_Odometry odom{};
    odom.header.frame_id = const_cast<char*>("world");
    odom.p_W = {1.25, -2.5, 0.75};
    odom.q_WB = {0.5, 0.5, -0.5, 0.5};
    odom.mode = tabv_msgs_MODE_TERRESTRIAL;

    const dds_duration_t period = static_cast<dds_duration_t>(1e9 / rate_hz);
    const dds_time_t end = dds_time() + static_cast<dds_duration_t>(seconds * 1e9);
    for (int64_t k = 0, next = dds_time(); !g_stop && next < end; next += period, ++k) {
      if (odometry) {
        odom.header.stamp_ns = 2500000000 + k * 1000000;
        odom.p_W.z = 0.75 + 0.001 * static_cast<double>(k);
        dds_write(wr, &odom);
      } else {
        dds_write(wr, &msg);
        if (count) ++msg.seq;
      }
      const dds_duration_t left = next + period - dds_time();
      if (left > 0) dds_sleepfor(left);
    }
    dds_delete(pp);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tabv_introspect_test_publisher: %s\n", e.what());
    return 1;
  }
  return 0;
}
