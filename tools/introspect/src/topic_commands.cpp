// The `tabv topic list|echo|hz|info` and `tabv node list` commands (behaviour of `ros2 topic` /
// `ros2 node`). Every wait is bounded by an option or interruptible by SIGINT/SIGTERM.
#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "command_support.hpp"
#include "commands_impl.hpp"
#include "discovery.hpp"
#include "dynamic_topic.hpp"
#include "tabv/introspect/rate_stats.hpp"
#include "tabv/introspect/sample_printer.hpp"
#include "tabv/runtime/dds.hpp"
#include "tabv/runtime/error.hpp"

namespace tabv::introspect {

namespace {

constexpr uint32_t kBatch = 32;

/// wait_for_publishers(), printing the one-line "no publisher" error when none is found.
std::vector<EndpointInfo> find_publishers(Discovery& discovery, const TopicArg& topic, double wait_s,
                                          const char* command, dds_domainid_t domain, Streams s) {
  std::vector<EndpointInfo> pubs = wait_for_publishers(discovery, topic, wait_s);
  if (pubs.empty()) {
    s.err << command << ": no publisher of '" << topic.display << "' found on domain " << domain << " within "
          << seconds_text(wait_s) << " s" << std::endl;
  }
  return pubs;
}

/// Reader QoS compatible with every publisher: reliable only if all are, transient-local (when
/// `durable`) only if all are, so that latched topics deliver their last sample.
dds_qos_t* mirror_qos(const std::vector<EndpointInfo>& pubs, bool durable, int32_t depth) {
  bool all_reliable = true;
  bool all_durable = true;
  int32_t pub_depth = 1;
  for (const EndpointInfo& p : pubs) {
    all_reliable = all_reliable && p.qos.reliability == DDS_RELIABILITY_RELIABLE;
    all_durable = all_durable && p.qos.durability != DDS_DURABILITY_VOLATILE;
    if (p.qos.history == DDS_HISTORY_KEEP_LAST) pub_depth = std::max(pub_depth, p.qos.depth);
  }
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, all_reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT, DDS_MSECS(100));
  const bool transient_local = durable && all_durable;
  dds_qset_durability(qos, transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, transient_local ? std::max(depth, pub_depth) : depth);
  return qos;
}

/// A reader of `topic` with `qos` (which it deletes) and a waitset on its data.
struct ReaderSet {
  Entity reader;
  Entity waitset;
  ReaderSet(dds_entity_t participant, dds_entity_t topic, dds_qos_t* qos, const std::string& display)
      : reader(dds_create_reader(participant, topic, qos, nullptr)), waitset(dds_create_waitset(participant)) {
    dds_delete_qos(qos);
    dds_check(reader.get(), "create a reader for '" + display + "'");
    dds_check(waitset.get(), "create a waitset");
    const dds_entity_t cond =
        dds_check(dds_create_readcondition(reader.get(), DDS_ANY_STATE), "create a read condition");
    dds_check(dds_waitset_attach(waitset.get(), cond, 0), "attach a read condition");
  }
  void wait_until(dds_time_t t) const { dds_waitset_wait_until(waitset.get(), nullptr, 0, t); }
};

/// Takes up to `max` valid samples, prints each followed by "---". Returns how many were printed.
std::size_t take_and_print(dds_entity_t reader, const SamplePrinter& printer, const PrintOptions& po, std::size_t max,
                           std::ostream& out) {
  std::size_t printed = 0;
  while (printed < max) {
    dds::LoanedSamples batch(reader, static_cast<int>(std::min<std::size_t>(kBatch, max - printed)));
    if (batch.size() == 0) break;
    for (int i = 0; i < batch.size(); ++i) {
      if (!batch.info(i).valid_data) continue;
      printer.print(batch.sample(i), out, po);
      out << "---" << std::endl;  // flush per sample: a consumer piping or killing us sees it
      ++printed;
    }
  }
  return printed;
}

/// The fallback for types the printer does not support: Cyclone's own sample print (no names).
std::size_t take_and_print_raw(dds_entity_t reader, std::size_t max, std::ostream& out) {
  std::size_t printed = 0;
  std::vector<char> text(1 << 16);
  while (printed < max) {
    ddsi_serdata* sd[kBatch];
    dds_sample_info_t si[kBatch];
    const auto want = static_cast<uint32_t>(std::min<std::size_t>(kBatch, max - printed));
    const dds_return_t n = dds_takecdr(reader, sd, want, si, DDS_ANY_STATE);
    if (n <= 0) break;
    for (dds_return_t i = 0; i < n; ++i) {
      if (si[i].valid_data) {
        text[0] = '\0';
        ddsi_serdata_print(sd[i], text.data(), text.size());
        out << text.data() << "\n---" << std::endl;
        ++printed;
      }
      ddsi_serdata_unref(sd[i]);
    }
  }
  return printed;
}

/// Splits a component full name "/ns/talker" into ("talker", "/ns"); "/talker" -> ("talker", "/").
std::pair<std::string, std::string> split_node_name(const std::string& full) {
  const std::size_t slash = full.rfind('/');
  if (slash == std::string::npos) return {full, "/"};
  return {full.substr(slash + 1), slash == 0 ? "/" : full.substr(0, slash)};
}

std::string duration_text(dds_duration_t d) {
  if (d == DDS_INFINITY) return "Infinite";
  return std::to_string(d) + " nanoseconds";
}

const char* reliability_text(dds_reliability_kind_t k) {
  return k == DDS_RELIABILITY_RELIABLE ? "RELIABLE" : "BEST_EFFORT";
}

const char* durability_text(dds_durability_kind_t k) {
  switch (k) {
    case DDS_DURABILITY_TRANSIENT_LOCAL:
      return "TRANSIENT_LOCAL";
    case DDS_DURABILITY_TRANSIENT:
      return "TRANSIENT";
    case DDS_DURABILITY_PERSISTENT:
      return "PERSISTENT";
    default:
      return "VOLATILE";
  }
}

const char* liveliness_text(dds_liveliness_kind_t k) {
  switch (k) {
    case DDS_LIVELINESS_MANUAL_BY_PARTICIPANT:
      return "MANUAL_BY_PARTICIPANT";
    case DDS_LIVELINESS_MANUAL_BY_TOPIC:
      return "MANUAL_BY_TOPIC";
    default:
      return "AUTOMATIC";
  }
}

void print_endpoint(const Discovery& discovery, const EndpointInfo& ep, std::ostream& out) {
  std::string node = user_data_value(ep.user_data, "node");
  if (node.empty()) {
    const ParticipantInfo* p = discovery.participant(ep.participant_key);
    if (p != nullptr && p->user_data == tabv::dds::kUserDataComponent) node = p->name;
  }
  const auto [name, ns] = node.empty()
                              ? std::pair<std::string, std::string>("_NODE_NAME_UNKNOWN_", "_NODE_NAMESPACE_UNKNOWN_")
                              : split_node_name(node);
  out << "Node name: " << name << '\n'
      << "Node namespace: " << ns << '\n'
      << "Topic type: " << ep.type_name << '\n'
      << "Endpoint type: " << (ep.is_publication ? "PUBLISHER" : "SUBSCRIPTION") << '\n'
      << "GID: " << format_gid(ep.key) << '\n'
      << "QoS profile:\n"
      << "  Reliability: " << reliability_text(ep.qos.reliability) << '\n';
  if (ep.qos.history == DDS_HISTORY_KEEP_ALL) {
    out << "  History (Depth): KEEP_ALL\n";
  } else {
    out << "  History (Depth): KEEP_LAST (" << ep.qos.depth << ")\n";
  }
  out << "  Durability: " << durability_text(ep.qos.durability) << '\n'
      << "  Lifespan: " << duration_text(ep.qos.lifespan) << '\n'
      << "  Deadline: " << duration_text(ep.qos.deadline) << '\n'
      << "  Liveliness: " << liveliness_text(ep.qos.liveliness) << '\n'
      << "  Liveliness lease duration: " << duration_text(ep.qos.lease_duration) << '\n';
}

}  // namespace

int topic_list(const ListOptions& o, Streams s) {
  return run_command("tabv topic list", s, [&] {
    ToolParticipant tool(o, "tabv topic list");
    Discovery discovery(tool.get());
    discovery.collect_until(dds_time() + to_duration(o.wait_s));
    std::map<std::string, std::vector<std::string>> topics;  // tabv name -> types
    for (const EndpointInfo* ep : discovery.endpoints()) {
      auto& types = topics[tabv::dds::from_dds_topic_name(ep->dds_topic)];
      if (std::find(types.begin(), types.end(), ep->type_name) == types.end()) types.push_back(ep->type_name);
    }
    for (const auto& [name, types] : topics) {
      s.out << name;
      if (o.show_types) {
        s.out << " [";
        for (std::size_t i = 0; i < types.size(); ++i) s.out << (i != 0 ? ", " : "") << types[i];
        s.out << ']';
      }
      s.out << '\n';
    }
    s.out.flush();
    return 0;
  });
}

int topic_echo(const EchoOptions& o, Streams s) {
  const char* command = "tabv topic echo";
  return run_command(command, s, [&] {
    if (o.count < 0) throw UsageError("--count must be positive");
    if (o.timeout_s < 0.0) throw UsageError("--timeout must be positive");
    const TopicArg topic(o.topic);
    ToolParticipant tool(o, command);
    Discovery discovery(tool.get());
    const std::vector<EndpointInfo> pubs = find_publishers(discovery, topic, o.wait_s, command, tool.domain(), s);
    if (pubs.empty()) return 1;
    DynamicTopic dynamic(tool.get(), pubs.front(), kTypeLookupTimeout);
    std::optional<SamplePrinter> printer;
    try {
      printer.emplace(dynamic.descriptor());
    } catch (const Error& e) {
      s.err << command << ": " << e.what() << "; printing samples in Cyclone's raw format" << std::endl;
    }
    const ReaderSet rs(tool.get(), dynamic.topic(), mirror_qos(pubs, true, 10), topic.display);
    PrintOptions po;
    po.max_elements = o.max_elements;
    const std::size_t target = o.once ? 1 : static_cast<std::size_t>(o.count);  // 0: unlimited
    const dds_time_t end = o.timeout_s > 0.0 ? dds_time() + to_duration(o.timeout_s) : DDS_NEVER;
    std::size_t received = 0;
    InterruptGuard interrupt;
    while (!g_interrupted && (target == 0 || received < target)) {
      const std::size_t max = target == 0 ? SIZE_MAX : target - received;
      received += printer ? take_and_print(rs.reader.get(), *printer, po, max, s.out)
                          : take_and_print_raw(rs.reader.get(), max, s.out);
      if (target != 0 && received >= target) break;
      const dds_time_t now = dds_time();
      if (now >= end) break;
      rs.wait_until(std::min<dds_time_t>(end, now + DDS_MSECS(100)));
    }
    if (target != 0 && received < target) {
      s.err << command << ": received " << received << " of " << target << " sample(s) on '" << topic.display
            << "' within " << seconds_text(o.timeout_s) << " s" << std::endl;
      return 1;
    }
    return 0;
  });
}

int topic_hz(const HzOptions& o, Streams s) {
  const char* command = "tabv topic hz";
  return run_command(command, s, [&] {
    if (o.window == 0) throw UsageError("--window must be at least 1");
    if (o.duration_s < 0.0) throw UsageError("--duration must be positive");
    const TopicArg topic(o.topic);
    ToolParticipant tool(o, command);
    Discovery discovery(tool.get());
    const std::vector<EndpointInfo> pubs = find_publishers(discovery, topic, o.wait_s, command, tool.domain(), s);
    if (pubs.empty()) return 1;
    DynamicTopic dynamic(tool.get(), pubs.front(), kTypeLookupTimeout);
    // Volatile on purpose: a burst of historical samples would distort the rate.
    const ReaderSet rs(tool.get(), dynamic.topic(), mirror_qos(pubs, false, 1000), topic.display);
    RateStats stats(o.window);
    const dds_time_t start = dds_time();
    const dds_time_t end = o.duration_s > 0.0 ? start + to_duration(o.duration_s) : DDS_NEVER;
    dds_time_t next_print = start + DDS_SECS(1);
    std::size_t printed_at = 0;
    char line[160];
    InterruptGuard interrupt;
    for (;;) {
      // Take everything pending; the arrival time is the time of the take (woken per sample).
      for (;;) {
        ddsi_serdata* sd[kBatch];
        dds_sample_info_t si[kBatch];
        const dds_return_t n = dds_takecdr(rs.reader.get(), sd, kBatch, si, DDS_ANY_STATE);
        if (n <= 0) break;
        const double t_s = 1e-9 * static_cast<double>(dds_time() - start);
        for (dds_return_t i = 0; i < n; ++i) {
          if (si[i].valid_data) stats.add(t_s);
          ddsi_serdata_unref(sd[i]);
        }
      }
      const dds_time_t now = dds_time();
      if (now >= next_print) {
        if (stats.messages() == printed_at) {
          if (printed_at > 0) s.out << "no new messages" << std::endl;
        } else if (const auto r = stats.report()) {
          std::snprintf(line, sizeof line, "average rate: %.3f\n\tmin: %.3fs max: %.3fs std dev: %.5fs window: %zu\n",
                        r->average_rate_hz, r->min_interval_s, r->max_interval_s, r->std_dev_s, r->window);
          s.out << line << std::flush;
        }
        printed_at = stats.messages();
        while (next_print <= now) next_print += DDS_SECS(1);
      }
      if (g_interrupted || now >= end) break;
      rs.wait_until(std::min(next_print, end));
    }
    if (stats.messages() == 0) {
      s.err << command << ": no sample received on '" << topic.display << "'" << std::endl;
      return 1;
    }
    return 0;
  });
}

int topic_info(const InfoOptions& o, Streams s) {
  const char* command = "tabv topic info";
  return run_command(command, s, [&] {
    const TopicArg topic(o.topic);
    ToolParticipant tool(o, command);
    Discovery discovery(tool.get());
    discovery.collect_until(dds_time() + to_duration(o.wait_s));
    const std::vector<EndpointInfo> pubs = matching(discovery, topic, true);
    const std::vector<EndpointInfo> subs = matching(discovery, topic, false);
    if (pubs.empty() && subs.empty()) {
      s.err << command << ": no publisher or subscription of '" << topic.display << "' found on domain "
            << tool.domain() << " within " << seconds_text(o.wait_s) << " s" << std::endl;
      return 1;
    }
    std::vector<std::string> types;
    for (const auto* list : {&pubs, &subs}) {
      for (const EndpointInfo& ep : *list) {
        if (std::find(types.begin(), types.end(), ep.type_name) == types.end()) types.push_back(ep.type_name);
      }
    }
    s.out << "Type: ";
    for (std::size_t i = 0; i < types.size(); ++i) s.out << (i != 0 ? ", " : "") << types[i];
    s.out << '\n';
    if (!o.verbose) {
      s.out << "Publisher count: " << pubs.size() << '\n' << "Subscription count: " << subs.size() << std::endl;
      return 0;
    }
    s.out << "\nPublisher count: " << pubs.size() << "\n\n";
    for (const EndpointInfo& ep : pubs) {
      print_endpoint(discovery, ep, s.out);
      s.out << '\n';
    }
    s.out << "Subscription count: " << subs.size() << "\n\n";
    for (const EndpointInfo& ep : subs) {
      print_endpoint(discovery, ep, s.out);
      s.out << '\n';
    }
    s.out.flush();
    return 0;
  });
}

int node_list(const CommonOptions& o, Streams s) {
  return run_command("tabv node list", s, [&] {
    ToolParticipant tool(o, "tabv node list");
    Discovery discovery(tool.get());
    discovery.collect_until(dds_time() + to_duration(o.wait_s));
    std::set<std::string> names;
    for (const ParticipantInfo* p : discovery.participants()) {
      if (p->user_data == tabv::dds::kUserDataComponent && !p->name.empty()) names.insert(p->name);
    }
    for (const std::string& name : names) s.out << name << '\n';
    s.out.flush();
    return 0;
  });
}

}  // namespace tabv::introspect
