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
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "command_support.hpp"
#include "commands_impl.hpp"
#include "discovery.hpp"
#include "dynamic_topic.hpp"
#include "sim_clock.hpp"
#include "tabv/introspect/rate_stats.hpp"
#include "tabv/introspect/sample_printer.hpp"
#include "tabv/runtime/dds.hpp"
#include "tabv/runtime/error.hpp"
#include "type_tree.hpp"

namespace tabv::introspect {

namespace {

constexpr uint32_t kBatch = 32;

/// What the commands that read a topic share: its publishers found within --wait, its type
/// resolved, a KEEP_ALL reader every publisher matches (keep_all_reader_qos) with a waitset on its
/// data, and the accounting of the samples it loses. A topic without a publisher within --wait is
/// bad input (UsageError: exit 2, as for every command that names a topic).
class TopicReader {
 public:
  TopicReader(const CommonOptions& o, const std::string& topic_arg, const char* command, int32_t max_queued,
              bool durable)
      : topic_(topic_arg), tool_(o, command), discovery_(tool_.get()) {
    if (max_queued < 1) throw UsageError("--max-queued must be at least 1");
    pubs_ = wait_for_publishers(discovery_, topic_, o.wait_s);
    if (pubs_.empty()) {
      throw UsageError("no publisher of '" + topic_.display + "' found on domain " + std::to_string(tool_.domain()) +
                       " within " + seconds_text(o.wait_s) + " s");
    }
    dynamic_ = std::make_unique<DynamicTopic>(tool_.get(), pubs_.front(), kTypeLookupTimeout);
    const QosChoice q = choose_qos(pubs_);
    dds_qos_t* qos = keep_all_reader_qos(q, max_queued, durable);
    reader_ = std::make_unique<Entity>(dds_create_reader(tool_.get(), dynamic_->topic(), qos, nullptr));
    dds_delete_qos(qos);
    dds_check(reader_->get(), "create a reader for '" + topic_.display + "'");
    waitset_ = std::make_unique<Entity>(dds_check(dds_create_waitset(tool_.get()), "create a waitset"));
    const dds_entity_t cond =
        dds_check(dds_create_readcondition(reader_->get(), DDS_ANY_STATE), "create a read condition");
    dds_check(dds_waitset_attach(waitset_->get(), cond, 0), "attach a read condition");
    const std::string who = command;  // "tabv topic echo"
    losses_ = std::make_unique<LossMonitor>(topic_.display, q.reliable, max_queued, "`" + who + "`");
  }
  const TopicArg& topic() const { return topic_; }
  ToolParticipant& tool() { return tool_; }
  Discovery& discovery() { return discovery_; }
  const DynamicTopic& dynamic() const { return *dynamic_; }
  dds_entity_t reader() const { return reader_->get(); }
  LossMonitor& losses() { return *losses_; }
  void check_losses(const char* command, std::ostream& err) { losses_->check(reader(), command, err); }
  void wait_until(dds_time_t t) const { dds_waitset_wait_until(waitset_->get(), nullptr, 0, t); }

 private:
  TopicArg topic_;
  ToolParticipant tool_;
  Discovery discovery_;
  std::vector<EndpointInfo> pubs_;
  std::unique_ptr<DynamicTopic> dynamic_;
  std::unique_ptr<Entity> reader_;  // deleted before the topic
  std::unique_ptr<Entity> waitset_;
  std::unique_ptr<LossMonitor> losses_;
};

/// The loop of the statistics commands (hz, bw, delay): `take()` takes what arrived, `report()`
/// prints once per second, until --duration or Ctrl-C; losses are reported as they are seen.
void stream(TopicReader& tr, double duration_s, const char* command, Streams s, const std::function<void()>& take,
            const std::function<void()>& report) {
  const dds_time_t start = dds_time();
  const dds_time_t end = duration_s > 0.0 ? start + to_duration(duration_s) : DDS_NEVER;
  dds_time_t next_print = start + DDS_SECS(1);
  InterruptGuard interrupt;
  for (;;) {
    take();
    const dds_time_t now = dds_time();
    if (now >= next_print) {
      report();
      tr.check_losses(command, s.err);
      while (next_print <= now) next_print += DDS_SECS(1);
    }
    if (g_interrupted || now >= end) break;
    tr.wait_until(std::min(next_print, end));
  }
  tr.check_losses(command, s.err);
}

/// The exit status of a statistics command after stream(): 1 (with a line) when samples were
/// lost or none arrived.
int stream_status(TopicReader& tr, std::size_t received, const char* command, Streams s) {
  if (received == 0) {
    s.err << command << ": no sample received on '" << tr.topic().display << "'" << std::endl;
    return 1;
  }
  if (tr.losses().missing() != 0) {
    s.err << command << ": " << tr.losses().missing() << " sample(s) of '" << tr.topic().display
          << "' lost: the figures count only those received" << std::endl;
    return 1;
  }
  return 0;
}

/// How echo prints one sample: the whole sample or one field, YAML-like or CSV.
class EchoFormat {
 public:
  EchoFormat(const SamplePrinter& printer, const EchoOptions& o, const std::string& topic) : printer_(printer), o_(o) {
    po_.max_elements = o.max_elements;
    if (!o.field.empty()) {
      try {
        field_ = printer.field(o.field);
      } catch (const Error& e) {
        throw UsageError(std::string(e.what()) + " (topic '" + topic + "')");
      }
    }
  }

  /// Prints `sample`; false when it has no value at the field (see SamplePrinter::print_field).
  bool print(const void* sample, std::ostream& out) const {
    const FieldPath* f = field_ ? &*field_ : nullptr;
    if (o_.csv) {
      if (!printer_.print_csv(sample, out, f)) return false;
      out << std::endl;  // flush per sample: a consumer piping or killing us sees it
      return true;
    }
    if (f != nullptr) {
      if (!printer_.print_field(sample, *f, out, po_)) return false;
    } else {
      printer_.print(sample, out, po_);
    }
    out << "---" << std::endl;
    return true;
  }

 private:
  const SamplePrinter& printer_;
  const EchoOptions& o_;
  PrintOptions po_;
  std::optional<FieldPath> field_;
};

/// Takes up to `max` valid samples and prints each. Returns how many were taken; counts those
/// without a value at the field in *skipped.
std::size_t take_and_print(dds_entity_t reader, const EchoFormat& format, std::size_t max, std::ostream& out,
                           std::size_t* skipped) {
  std::size_t taken = 0;
  while (taken < max) {
    dds::LoanedSamples batch(reader, static_cast<int>(std::min<std::size_t>(kBatch, max - taken)));
    if (batch.size() == 0) break;
    for (int i = 0; i < batch.size(); ++i) {
      if (!batch.info(i).valid_data) continue;
      if (!format.print(batch.sample(i), out)) ++*skipped;
      ++taken;
    }
  }
  return taken;
}

/// Takes every pending sample as serialized data and calls `on_sample(serdata, info, t_s)` for
/// each valid one, t_s the time of the take in seconds since `start`.
template <class OnSample>
void take_cdr(dds_entity_t reader, OnSample on_sample, dds_time_t start) {
  for (;;) {
    ddsi_serdata* sd[kBatch];
    dds_sample_info_t si[kBatch];
    const dds_return_t n = dds_takecdr(reader, sd, kBatch, si, DDS_ANY_STATE);
    if (n <= 0) break;
    const double t_s = 1e-9 * static_cast<double>(dds_time() - start);
    for (dds_return_t i = 0; i < n; ++i) {
      if (si[i].valid_data) on_sample(sd[i], si[i], t_s);
      ddsi_serdata_unref(sd[i]);
    }
  }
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

/// The node an endpoint belongs to: its user data "node=…", else its participant's name when
/// that participant is a component.
std::string node_of(const Discovery& discovery, const EndpointInfo& ep) {
  std::string node = user_data_value(ep.user_data, "node");
  if (node.empty()) {
    const ParticipantInfo* p = discovery.participant(ep.participant_key);
    if (p != nullptr && p->user_data == tabv::dds::kUserDataComponent) node = p->name;
  }
  return node;
}

void print_endpoint(const Discovery& discovery, const EndpointInfo& ep, std::ostream& out) {
  const std::string node = node_of(discovery, ep);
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
    TopicReader tr(o, o.topic, command, o.max_queued, true);
    const TopicArg& topic = tr.topic();
    std::optional<SamplePrinter> printer;
    try {
      printer.emplace(tr.dynamic().descriptor());
    } catch (const Error& e) {
      if (!o.field.empty() || o.csv) throw UsageError(std::string(e.what()) + ": --field and --csv need field names");
      s.err << command << ": " << e.what() << "; printing samples in Cyclone's raw format" << std::endl;
    }
    std::optional<EchoFormat> format;
    if (printer) format.emplace(*printer, o, topic.display);
    const std::size_t target = o.once ? 1 : static_cast<std::size_t>(o.count);  // 0: unlimited
    const dds_time_t end = o.timeout_s > 0.0 ? dds_time() + to_duration(o.timeout_s) : DDS_NEVER;
    std::size_t received = 0;
    std::size_t skipped = 0;
    bool told_skipped = false;
    InterruptGuard interrupt;
    while (!g_interrupted && (target == 0 || received < target)) {
      const std::size_t max = target == 0 ? SIZE_MAX : target - received;
      received += format ? take_and_print(tr.reader(), *format, max, s.out, &skipped)
                         : take_and_print_raw(tr.reader(), max, s.out);
      if (skipped != 0 && !told_skipped) {
        s.err << command << ": a sample has no value at '" << o.field
              << "' (a shorter sequence or an absent optional member): such samples print nothing" << std::endl;
        told_skipped = true;
      }
      tr.check_losses(command, s.err);
      if (target != 0 && received >= target) break;
      const dds_time_t now = dds_time();
      if (now >= end) break;
      tr.wait_until(std::min<dds_time_t>(end, now + DDS_MSECS(100)));
    }
    tr.check_losses(command, s.err);
    if (tr.losses().missing() != 0) {
      s.err << command << ": " << tr.losses().missing() << " sample(s) of '" << topic.display
            << "' lost: the output is incomplete" << std::endl;
      return 1;
    }
    if (target != 0 && received < target) {
      s.err << command << ": received " << received << " of " << target << " sample(s) on '" << topic.display
            << "' within " << seconds_text(o.timeout_s) << " s" << std::endl;
      return 1;
    }
    return 0;
  });
}

int topic_hz(const WindowOptions& o, Streams s) {
  const char* command = "tabv topic hz";
  return run_command(command, s, [&] {
    if (o.window == 0) throw UsageError("--window must be at least 1");
    if (o.duration_s < 0.0) throw UsageError("--duration must be positive");
    // Volatile on purpose: a burst of historical samples would distort the rate.
    TopicReader tr(o, o.topic, command, o.max_queued, false);
    RateStats stats(o.window);
    const dds_time_t start = dds_time();
    std::size_t printed_at = 0;
    auto take = [&] {
      // The arrival time is the time of the take (woken per sample).
      take_cdr(
          tr.reader(), [&](ddsi_serdata*, const dds_sample_info_t&, double t_s) { stats.add(t_s); }, start);
    };
    auto report = [&] {
      if (stats.messages() == printed_at) {
        if (printed_at > 0) s.out << "no new messages" << std::endl;
      } else if (const auto r = stats.report()) {
        char line[160];
        std::snprintf(line, sizeof line, "average rate: %.3f\n\tmin: %.3fs max: %.3fs std dev: %.5fs window: %zu\n",
                      r->average_rate_hz, r->min_interval_s, r->max_interval_s, r->std_dev_s, r->window);
        s.out << line << std::flush;
      }
      printed_at = stats.messages();
    };
    stream(tr, o.duration_s, command, s, take, report);
    return stream_status(tr, stats.messages(), command, s);
  });
}

namespace {

/// "12.34 KB" (1000-based, as ros2 topic bw), whole bytes below 1000.
std::string bytes_text(double bytes, const char* suffix = "") {
  char buf[64];
  if (bytes < 1000.0) {
    std::snprintf(buf, sizeof buf, "%.0f B%s", bytes, suffix);
  } else if (bytes < 1e6) {
    std::snprintf(buf, sizeof buf, "%.2f KB%s", bytes / 1e3, suffix);
  } else {
    std::snprintf(buf, sizeof buf, "%.2f MB%s", bytes / 1e6, suffix);
  }
  return buf;
}

}  // namespace

int topic_bw(const WindowOptions& o, Streams s) {
  const char* command = "tabv topic bw";
  return run_command(command, s, [&] {
    if (o.window < 2) throw UsageError("--window must be at least 2");
    if (o.duration_s < 0.0) throw UsageError("--duration must be positive");
    TopicReader tr(o, o.topic, command, o.max_queued, false);
    WindowStats sizes(o.window);
    WindowStats times(o.window);
    std::size_t received = 0;
    const dds_time_t start = dds_time();
    auto take = [&] {
      take_cdr(
          tr.reader(),
          [&](ddsi_serdata* sd, const dds_sample_info_t&, double t_s) {
            sizes.add(ddsi_serdata_size(sd));  // the serialized message, with its 4-byte encoding header
            times.add(t_s);
            ++received;
          },
          start);
    };
    auto report = [&] {
      const auto w = sizes.summary();
      if (!w) return;
      // As ros2 topic bw: the bytes of the window's messages over the time since its first one.
      const double span_s = 1e-9 * static_cast<double>(dds_time() - start) - times.recent(w->count - 1);
      const double rate = span_s > 0.0 ? w->sum / span_s : 0.0;
      s.out << bytes_text(rate, "/s") << " from " << w->count
            << " messages\n\tMessage size mean: " << bytes_text(w->mean) << " min: " << bytes_text(w->min)
            << " max: " << bytes_text(w->max) << std::endl;
    };
    stream(tr, o.duration_s, command, s, take, report);
    return stream_status(tr, received, command, s);
  });
}

namespace {

/// A tabv::msgs::Header-like `header.stamp_ns` (int64) of a type, or an error naming the type.
FieldPath stamp_field(const SamplePrinter& type, const std::string& topic) {
  FieldPath f;
  try {
    f = type.field("header.stamp_ns");
  } catch (const Error&) {
    throw UsageError("type " + type.type_name() + " of '" + topic +
                     "' has no header.stamp_ns: topic delay needs messages with a header");
  }
  if (f.node->kind != Kind::kInt64) {
    throw UsageError("type " + type.type_name() + " of '" + topic + "': header.stamp_ns is no int64");
  }
  return f;
}

}  // namespace

int topic_delay(const DelayOptions& o, Streams s) {
  const char* command = "tabv topic delay";
  return run_command(command, s, [&] {
    if (o.window == 0) throw UsageError("--window must be at least 1");
    if (o.duration_s < 0.0) throw UsageError("--duration must be positive");
    check_clock_option(o.clock);
    TopicReader tr(o, o.topic, command, o.max_queued, false);
    const SamplePrinter type(tr.dynamic().descriptor());
    const FieldPath stamp = stamp_field(type, tr.topic().display);
    // The topic's publishers were found: /clock's, if any, are known by now (--clock sim waits).
    const std::unique_ptr<SimTime> sim = open_clock(o.clock, tr.discovery(), tr.tool(), o.wait_s);
    s.out << "delay of '" << tr.topic().display << "' from header.stamp_ns to "
          << (sim ? "the sim time of /clock" : "the wall clock") << std::endl;
    WindowStats delays(o.window);
    std::size_t received = 0;
    std::size_t before_clock = 0;
    auto take = [&] {
      for (;;) {
        dds::LoanedSamples batch(tr.reader(), static_cast<int>(kBatch));
        if (batch.size() == 0) break;
        const int64_t now = sim ? sim->now_ns() : dds_time();  // the wall clock: system time, as WallClock
        for (int i = 0; i < batch.size(); ++i) {
          if (!batch.info(i).valid_data) continue;
          ++received;
          if (now < 0) {
            ++before_clock;  // no /clock value yet
            continue;
          }
          const uint8_t* p = locate(type.type_tree(), stamp, static_cast<const uint8_t*>(batch.sample(i)));
          if (p == nullptr) continue;
          delays.add(1e-9 * static_cast<double>(now - load<int64_t>(p)));
        }
      }
    };
    auto report = [&] {
      const auto w = delays.summary();
      if (!w) return;
      char line[200];
      std::snprintf(line, sizeof line, "average delay: %.6f\n\tmin: %.6fs max: %.6fs std dev: %.6fs window: %zu\n",
                    w->mean, w->min, w->max, w->std_dev, w->count);
      s.out << line << std::flush;
    };
    stream(tr, o.duration_s, command, s, take, report);
    if (before_clock != 0) {
      s.err << command << ": " << before_clock << " sample(s) arrived before the first /clock value, not counted"
            << std::endl;
    }
    return stream_status(tr, received, command, s);
  });
}

int topic_type(const TopicOptions& o, Streams s) {
  const char* command = "tabv topic type";
  return run_command(command, s, [&] {
    const TopicArg topic(o.topic);
    ToolParticipant tool(o, command);
    Discovery discovery(tool.get());
    // Any endpoint gives the type: stop waiting at the first, then take what else is there.
    const dds_time_t deadline = dds_time() + to_duration(o.wait_s);
    discovery.poll();
    while (matching(discovery, topic, true).empty() && matching(discovery, topic, false).empty() &&
           dds_time() < deadline) {
      discovery.wait(std::min<dds_duration_t>(deadline - dds_time(), DDS_MSECS(50)));
    }
    discovery.wait(DDS_MSECS(50));
    std::set<std::string> types;
    for (const bool pub : {true, false}) {
      for (const EndpointInfo& ep : matching(discovery, topic, pub)) types.insert(ep.type_name);
    }
    if (types.empty()) {
      throw UsageError("no publisher or subscription of '" + topic.display + "' found on domain " +
                       std::to_string(tool.domain()) + " within " + seconds_text(o.wait_s) + " s");
    }
    for (const std::string& t : types) s.out << t << '\n';
    s.out.flush();
    return 0;
  });
}

int topic_find(const FindOptions& o, Streams s) {
  const char* command = "tabv topic find";
  return run_command(command, s, [&] {
    if (o.type.empty()) throw UsageError("the type name is empty");
    ToolParticipant tool(o, command);
    Discovery discovery(tool.get());
    discovery.collect_until(dds_time() + to_duration(o.wait_s));
    std::set<std::string> topics;
    for (const EndpointInfo* ep : discovery.endpoints()) {
      if (ep->type_name == o.type) topics.insert(tabv::dds::from_dds_topic_name(ep->dds_topic));
    }
    if (topics.empty()) {
      throw UsageError("no topic of type '" + o.type + "' found on domain " + std::to_string(tool.domain()) +
                       " within " + seconds_text(o.wait_s) + " s");
    }
    for (const std::string& t : topics) s.out << t << '\n';
    s.out.flush();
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
      throw UsageError("no publisher or subscription of '" + topic.display + "' found on domain " +
                       std::to_string(tool.domain()) + " within " + seconds_text(o.wait_s) + " s");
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

int node_info(const NodeOptions& o, Streams s) {
  const char* command = "tabv node info";
  return run_command(command, s, [&] {
    if (o.node.empty()) throw UsageError("the node name is empty");
    const std::string name = o.node[0] == '/' ? o.node : "/" + o.node;
    ToolParticipant tool(o, command);
    Discovery discovery(tool.get());
    discovery.collect_until(dds_time() + to_duration(o.wait_s));
    std::set<std::string> nodes;
    for (const ParticipantInfo* p : discovery.participants()) {
      if (p->user_data == tabv::dds::kUserDataComponent && !p->name.empty()) nodes.insert(p->name);
    }
    if (nodes.count(name) == 0) {
      std::string known;
      for (const std::string& n : nodes) known += (known.empty() ? "" : ", ") + n;
      throw UsageError("no node '" + name + "' found on domain " + std::to_string(tool.domain()) + " within " +
                       seconds_text(o.wait_s) + " s (nodes: " + (known.empty() ? "none" : known) + ")");
    }
    std::map<std::string, std::set<std::string>> pubs;  // topic -> types
    std::map<std::string, std::set<std::string>> subs;
    for (const EndpointInfo* ep : discovery.endpoints()) {
      if (node_of(discovery, *ep) != name) continue;
      (ep->is_publication ? pubs : subs)[tabv::dds::from_dds_topic_name(ep->dds_topic)].insert(ep->type_name);
    }
    auto list = [&](const char* title, const std::map<std::string, std::set<std::string>>& topics) {
      s.out << "  " << title << ":\n";
      for (const auto& [topic, types] : topics) {
        s.out << "    " << topic << ": ";
        bool first = true;
        for (const std::string& t : types) {
          s.out << (first ? "" : ", ") << t;
          first = false;
        }
        s.out << '\n';
      }
    };
    s.out << name << '\n';
    list("Subscribers", subs);
    list("Publishers", pubs);
    s.out.flush();
    return 0;
  });
}

}  // namespace tabv::introspect
