// `tabv bag record | info | play`: MCAP recordings of any topic of the domain, with no generated
// code (the XTypes type discovery that echo uses). Messages are JSON (sample_json.hpp) with a JSON
// Schema per type, so Foxglove shows every field; each channel's metadata keeps what play needs
// to recreate the exact DDS type (the topic descriptor: serializer ops and XTypes type
// information) and the publisher's QoS.
#include <dds/dds.h>
// clang-format off
#include <dds/ddsi/ddsi_xqos.h>
#include <dds/ddsi/ddsi_cdrstream.h>
// clang-format on

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "base64.hpp"
#include "command_support.hpp"
#include "commands_impl.hpp"
#include "discovery.hpp"
#include "dynamic_topic.hpp"
#include "tabv/introspect/foxglove.hpp"
#include "tabv/introspect/mcap.hpp"
#include "tabv/introspect/sample_json.hpp"
#include "tabv/introspect/sample_printer.hpp"
#include "tabv/runtime/dds.hpp"
#include "tabv/runtime/error.hpp"

namespace tabv::introspect {

namespace {

constexpr int kBatch = tabv::dds::LoanedSamples::kMaxBatch;
constexpr dds_duration_t kHousekeepingPeriod = DDS_MSECS(200);

// ---- what a channel's metadata keeps --------------------------------------------------------

/// The metadata keys of a recorded channel (all values are strings).
namespace meta {
constexpr const char* kDdsTopic = "dds_topic";
constexpr const char* kDdsType = "dds_type";
constexpr const char* kReliability = "reliability";  // "reliable" | "best_effort"
constexpr const char* kDurability = "durability";    // "transient_local" | "volatile"
constexpr const char* kHistoryDepth = "history_depth";
constexpr const char* kSize = "dds_size";
constexpr const char* kAlign = "dds_align";
constexpr const char* kFlagset = "dds_flagset";
constexpr const char* kOps = "dds_ops";                           // base64 of the serializer ops, u32 little-endian
constexpr const char* kNops = "dds_nops";                         // the descriptor's instruction count (m_nops)
constexpr const char* kKeys = "dds_keys";                         // "name:offset:index" separated by ';'
constexpr const char* kTypeInformation = "dds_type_information";  // base64 (XCDR2 TypeInformation)
constexpr const char* kTypeMapping = "dds_type_mapping";          // base64 (XCDR2 TypeMapping)
constexpr const char* kDataRepresentation = "dds_data_representation";
}  // namespace meta

std::map<std::string, std::string> descriptor_metadata(const dds_topic_descriptor_t& d) {
  std::map<std::string, std::string> m;
  m[meta::kDdsType] = d.m_typename;
  m[meta::kSize] = std::to_string(d.m_size);
  m[meta::kAlign] = std::to_string(d.m_align);
  m[meta::kFlagset] = std::to_string(d.m_flagset);
  std::string ops;
  // m_nops counts instructions; the array is longer (operands, jumps): Cyclone counts its words.
  const uint32_t words = dds_stream_countops(d.m_ops, d.m_nkeys, d.m_keys);
  m[meta::kNops] = std::to_string(d.m_nops);
  for (uint32_t i = 0; i < words; ++i) {
    for (int b = 0; b < 4; ++b) ops += static_cast<char>((d.m_ops[i] >> (8 * b)) & 0xff);
  }
  m[meta::kOps] = base64(ops.data(), ops.size());
  std::string keys;
  for (uint32_t i = 0; i < d.m_nkeys; ++i) {
    if (i != 0) keys += ';';
    keys += std::string(d.m_keys[i].m_name) + ":" + std::to_string(d.m_keys[i].m_offset) + ":" +
            std::to_string(d.m_keys[i].m_idx);
  }
  m[meta::kKeys] = keys;
  m[meta::kTypeInformation] = base64(d.type_information.data, d.type_information.sz);
  m[meta::kTypeMapping] = base64(d.type_mapping.data, d.type_mapping.sz);
  m[meta::kDataRepresentation] = std::to_string(d.restrict_data_representation);
  return m;
}

std::string default_bag_name() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  localtime_r(&now, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, "tabv_%Y-%m-%d-%H-%M-%S.mcap", &tm);
  return buf;
}

/// One recorded topic: its type, reader and channel. Members are destroyed in reverse order: the
/// reader before the topic it reads.
struct Recorded {
  std::string display;
  std::unique_ptr<DynamicTopic> topic;
  std::unique_ptr<SamplePrinter> type;
  std::unique_ptr<Entity> reader;
  uint16_t channel = 0;
  uint32_t sequence = 0;
  std::unique_ptr<LossMonitor> losses;
  bool converted = false;            // --foxglove: a source of Foxglove channels
  uint64_t conversion_failures = 0;  // its messages that did not convert
};

/// The conversion options of the command line as the converter's.
foxglove::Options foxglove_options(const FoxgloveConversion& c, const std::string& default_tf) {
  if (!(c.trajectory_step_s > 0.0) || !std::isfinite(c.trajectory_step_s)) {
    throw UsageError("--trajectory-step must be positive");
  }
  if (c.body_frame.empty()) throw UsageError("--body-frame must not be empty");
  if (!(c.occupancy_period_s >= 0.0) || !std::isfinite(c.occupancy_period_s)) {
    throw UsageError("--occupancy-period must not be negative");
  }
  foxglove::Options fo;
  fo.tf_topic = c.tf_from.empty() ? default_tf : TopicArg(c.tf_from).display;
  fo.body_frame = c.body_frame;
  fo.trajectory_step_s = c.trajectory_step_s;
  fo.occupancy_period_s = c.occupancy_period_s;
  return fo;
}

class Recorder {
 public:
  Recorder(const RecordOptions& o, ToolParticipant& tool, Discovery& discovery, Streams s)
      : o_(o),
        tool_(tool),
        discovery_(discovery),
        s_(s),
        waitset_(dds_check(dds_create_waitset(tool.get()), "create a waitset")) {}

  /// Opens the file (after the topic arguments were checked, so that bad input leaves no file).
  void open(const std::string& path) {
    path_ = path;
    mcap::Writer::Options wo;
    wo.chunk_size_bytes = o_.chunk_size_bytes;
    wo.library = "tabv bag record";
    writer_ = std::make_unique<mcap::Writer>(path, wo);
    if (o_.foxglove) foxglove_ = std::make_unique<foxglove::ChannelWriter>(*writer_, foxglove_options_);
  }
  void set_foxglove_options(foxglove::Options fo) { foxglove_options_ = std::move(fo); }

  /// Subscribes to `dds_topic` with the type and QoS of its publishers `pubs`. False (with a
  /// message) when its type cannot be resolved or written as JSON.
  bool add(const std::string& dds_topic, const std::vector<EndpointInfo>& pubs) {
    const std::string display = tabv::dds::from_dds_topic_name(dds_topic);
    auto r = std::make_unique<Recorded>();
    r->display = display;
    try {
      r->topic = std::make_unique<DynamicTopic>(tool_.get(), pubs.front(), kTypeLookupTimeout);
      r->type = std::make_unique<SamplePrinter>(r->topic->descriptor());
    } catch (const Error& e) {
      s_.err << kCommand << ": cannot record '" << display << "': " << e.what() << std::endl;
      return false;
    }
    const QosChoice q = choose_qos(pubs);
    r->losses = std::make_unique<LossMonitor>(display, q.reliable, o_.max_queued, "the recorder");
    dds_qos_t* qos = keep_all_reader_qos(q, o_.max_queued, true);
    const dds_entity_t reader = dds_create_reader(tool_.get(), r->topic->topic(), qos, nullptr);
    dds_delete_qos(qos);
    r->reader = std::make_unique<Entity>(dds_check(reader, "create a reader for '" + display + "'"));
    const dds_entity_t cond =
        dds_check(dds_create_readcondition(r->reader->get(), DDS_ANY_STATE), "create a read condition");
    dds_check(dds_waitset_attach(waitset_.get(), cond, 0), "attach a read condition");

    const dds_topic_descriptor_t& d = r->topic->descriptor();
    auto schema = schemas_.find(d.m_typename);
    if (schema == schemas_.end()) {
      schema =
          schemas_.emplace(d.m_typename, writer_->add_schema(d.m_typename, "jsonschema", json_schema(*r->type))).first;
    }
    std::map<std::string, std::string> metadata = descriptor_metadata(d);
    metadata[meta::kDdsTopic] = dds_topic;
    metadata[meta::kReliability] = q.reliable ? "reliable" : "best_effort";
    metadata[meta::kDurability] = q.transient_local ? "transient_local" : "volatile";
    metadata[meta::kHistoryDepth] = q.depth == 0 ? "all" : std::to_string(q.depth);
    r->channel = writer_->add_channel(schema->second, display, "json", metadata);
    s_.out << kCommand << ": recording '" << display << "' (" << d.m_typename << ", " << metadata[meta::kReliability]
           << ", " << metadata[meta::kDurability] << ")" << std::endl;
    if (foxglove_) {
      const std::map<std::string, std::string> before = foxglove_->outputs();
      r->converted = foxglove_->add_source(display, d.m_typename);
      for (const auto& [topic, schema_name] : foxglove_->outputs()) {
        if (before.count(topic) == 0) {
          s_.out << kCommand << ": writing '" << topic << "' (" << schema_name << ") from '" << display << "'"
                 << std::endl;
        }
      }
    }
    recorded_.push_back(std::move(r));
    return true;
  }

  /// With -a: subscribes to every topic with a publisher not seen before.
  void add_new_topics() {
    std::map<std::string, std::vector<EndpointInfo>> by_topic;
    for (const EndpointInfo* ep : discovery_.endpoints()) {
      if (ep->is_publication && tried_.count(ep->dds_topic) == 0) by_topic[ep->dds_topic].push_back(*ep);
    }
    for (const auto& [dds_topic, pubs] : by_topic) {
      tried_.insert(dds_topic);
      add(dds_topic, pubs);
    }
  }
  void mark_tried(const std::string& dds_topic) { tried_.insert(dds_topic); }

  /// Takes what every reader has and writes it. Returns the number of messages written.
  std::size_t drain() {
    std::size_t written = 0;
    for (auto& r : recorded_) {
      for (;;) {
        tabv::dds::LoanedSamples batch(r->reader->get(), kBatch);
        if (batch.size() == 0) break;
        const auto log_time = static_cast<uint64_t>(dds_time());
        for (int i = 0; i < batch.size(); ++i) {
          if (!batch.info(i).valid_data) continue;
          json_.clear();
          append_json(*r->type, batch.sample(i), json_);
          const auto publish_time = static_cast<uint64_t>(batch.info(i).source_timestamp);
          writer_->write_message(r->channel, r->sequence++, log_time, publish_time, json_);
          ++written;
          if (r->converted) convert(*r, log_time, publish_time);
        }
        if (batch.size() < kBatch) break;
      }
    }
    return written;
  }

  /// --foxglove: the Foxglove messages of the sample in json_ (a failure is reported, once per topic;
  /// the raw message is recorded anyway).
  void convert(Recorded& r, uint64_t log_time, uint64_t publish_time) {
    try {
      foxglove_->write(r.display, json_, log_time, publish_time);
    } catch (const foxglove::InputError& e) {
      if (r.conversion_failures++ == 0) {
        s_.err << kCommand << ": cannot convert a sample for Foxglove: " << e.what() << std::endl;
      }
    }
  }

  /// Reads the sample-lost and sample-rejected statuses; reports new losses on stderr.
  void check_losses() {
    for (auto& r : recorded_) r->losses->check(r->reader->get(), kCommand, s_.err);
  }

  void wait_until(dds_time_t t) const { dds_waitset_wait_until(waitset_.get(), nullptr, 0, t); }

  /// Finishes the file and prints the summary. Returns the exit code: 1 when samples were lost.
  int finish(double seconds) {
    drain();
    check_losses();
    writer_->finish();
    uint64_t lost = 0;
    uint64_t unconverted = 0;
    for (const auto& r : recorded_) {
      lost += r->losses->missing();
      unconverted += r->conversion_failures;
    }
    const mcap::Statistics& st = writer_->statistics();
    char line[256];
    std::snprintf(line, sizeof line, "%s: %" PRIu64 " messages on %zu topic(s) in %.1f s, %.2f MB, to %s", kCommand,
                  st.message_count, recorded_.size(), seconds, static_cast<double>(writer_->bytes_written()) / 1e6,
                  path_.c_str());
    s_.out << line << std::endl;
    if (foxglove_) {
      s_.out << kCommand << ": " << foxglove_->messages_written() << " of them Foxglove messages on "
             << foxglove_->outputs().size() << " topic(s)" << std::endl;
    }
    if (unconverted != 0) {
      s_.err << kCommand << ": " << unconverted << " sample(s) not converted for Foxglove" << std::endl;
    }
    if (lost != 0) {
      s_.err << kCommand << ": " << lost << " sample(s) lost: the recording is incomplete" << std::endl;
      return 1;
    }
    return unconverted != 0 ? 1 : 0;
  }

  static constexpr const char* kCommand = "tabv bag record";

 private:
  const RecordOptions& o_;
  ToolParticipant& tool_;
  Discovery& discovery_;
  Streams s_;
  Entity waitset_;
  std::string path_;
  std::unique_ptr<mcap::Writer> writer_;
  foxglove::Options foxglove_options_;
  std::unique_ptr<foxglove::ChannelWriter> foxglove_;  // --foxglove; uses writer_
  std::map<std::string, uint16_t> schemas_;            // type name -> schema id
  std::set<std::string> tried_;                        // DDS topics subscribed to or given up
  std::vector<std::unique_ptr<Recorded>> recorded_;
  std::string json_;
};

std::string time_text(uint64_t ns) {
  const auto seconds = static_cast<std::time_t>(ns / 1000000000u);
  std::tm tm{};
  localtime_r(&seconds, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S", &tm);
  char out[96];
  std::snprintf(out, sizeof out, "%s.%09" PRIu64 " (%" PRIu64 " ns)", buf, ns % 1000000000u, ns);
  return out;
}

std::string size_text(uint64_t bytes) {
  char buf[64];
  if (bytes >= 1000000) {
    std::snprintf(buf, sizeof buf, "%.2f MB", static_cast<double>(bytes) / 1e6);
  } else if (bytes >= 1000) {
    std::snprintf(buf, sizeof buf, "%.1f kB", static_cast<double>(bytes) / 1e3);
  } else {
    std::snprintf(buf, sizeof buf, "%" PRIu64 " B", bytes);
  }
  return buf;
}

std::string value_or(const std::map<std::string, std::string>& m, const std::string& key, const std::string& dflt) {
  const auto it = m.find(key);
  return it == m.end() ? dflt : it->second;
}

constexpr const char* kPlayNode = "/tabv_bag_play";

/// A recorded channel's DDS type, rebuilt from its metadata (see descriptor_metadata()).
class RecordedType {
 public:
  explicit RecordedType(const mcap::Channel& ch) {
    auto get = [&](const char* key) {
      const auto it = ch.metadata.find(key);
      if (it == ch.metadata.end()) {
        throw UsageError("channel '" + ch.topic + "' has no '" + key +
                         "' in its metadata (was it recorded by `tabv bag record`?)");
      }
      return it->second;
    };
    auto number = [&](const char* key) {
      const std::string text = get(key);
      try {
        return static_cast<uint32_t>(std::stoul(text));
      } catch (const std::exception&) {
        throw UsageError("channel '" + ch.topic + "': metadata '" + key + "' = '" + text + "' is not a number");
      }
    };
    auto bytes = [&](const char* key) {
      auto b = from_base64(get(key));
      if (!b) throw UsageError("channel '" + ch.topic + "': metadata '" + key + "' is not base64");
      return std::move(*b);
    };
    name_ = get(meta::kDdsType);
    const std::vector<uint8_t> ops = bytes(meta::kOps);
    if (ops.empty() || ops.size() % 4 != 0) throw UsageError("channel '" + ch.topic + "': bad serializer ops");
    for (std::size_t i = 0; i < ops.size(); i += 4) {
      ops_.push_back(uint32_t{ops[i]} | uint32_t{ops[i + 1]} << 8 | uint32_t{ops[i + 2]} << 16 |
                     uint32_t{ops[i + 3]} << 24);
    }
    const std::string keys = get(meta::kKeys);
    for (std::size_t pos = 0; pos < keys.size();) {
      std::size_t end = keys.find(';', pos);
      if (end == std::string::npos) end = keys.size();
      const std::string item = keys.substr(pos, end - pos);
      const std::size_t a = item.find(':');
      const std::size_t b = item.find(':', a == std::string::npos ? a : a + 1);
      if (a == std::string::npos || b == std::string::npos) {
        throw UsageError("channel '" + ch.topic + "': bad key list '" + keys + "'");
      }
      key_names_.push_back(item.substr(0, a));
      key_offsets_.emplace_back(static_cast<uint32_t>(std::stoul(item.substr(a + 1, b - a - 1))),
                                static_cast<uint32_t>(std::stoul(item.substr(b + 1))));
      pos = end + 1;
    }
    for (std::size_t i = 0; i < key_names_.size(); ++i) {
      keys_.push_back(dds_key_descriptor_t{key_names_[i].c_str(), key_offsets_[i].first, key_offsets_[i].second});
    }
    type_information_ = bytes(meta::kTypeInformation);
    type_mapping_ = bytes(meta::kTypeMapping);
    descriptor_ = std::make_unique<dds_topic_descriptor_t>(
        dds_topic_descriptor_t{number(meta::kSize),
                               number(meta::kAlign),
                               number(meta::kFlagset),
                               static_cast<uint32_t>(keys_.size()),
                               name_.c_str(),
                               keys_.empty() ? nullptr : keys_.data(),
                               number(meta::kNops),
                               ops_.data(),
                               "",
                               {type_information_.data(), static_cast<uint32_t>(type_information_.size())},
                               {type_mapping_.data(), static_cast<uint32_t>(type_mapping_.size())},
                               number(meta::kDataRepresentation)});
  }
  const dds_topic_descriptor_t& descriptor() const { return *descriptor_; }

 private:
  std::string name_;
  std::vector<uint32_t> ops_;
  std::vector<std::string> key_names_;
  std::vector<std::pair<uint32_t, uint32_t>> key_offsets_;
  std::vector<dds_key_descriptor_t> keys_;
  std::vector<uint8_t> type_information_;
  std::vector<uint8_t> type_mapping_;
  std::unique_ptr<dds_topic_descriptor_t> descriptor_;
};

/// Publishes one recorded channel with its recorded type and QoS.
class Player {
 public:
  Player(dds_entity_t participant, const mcap::Channel& ch) : type_(ch), printer_(type_.descriptor()) {
    const std::string dds_topic = value_or(ch.metadata, meta::kDdsTopic, tabv::dds::to_dds_topic_name(ch.topic));
    topic_ = std::make_unique<Entity>(
        dds_check(dds_create_topic(participant, &type_.descriptor(), dds_topic.c_str(), nullptr, nullptr),
                  "create topic '" + ch.topic + "' of type " + type_.descriptor().m_typename));
    dds_qos_t* qos = dds_create_qos();
    const bool reliable = value_or(ch.metadata, meta::kReliability, "reliable") == "reliable";
    const bool latched = value_or(ch.metadata, meta::kDurability, "volatile") == "transient_local";
    const std::string depth = value_or(ch.metadata, meta::kHistoryDepth, "1");
    dds_qset_reliability(qos, reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT, DDS_MSECS(100));
    dds_qset_durability(qos, latched ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
    if (depth == "all") {
      dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
    } else {
      dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, std::max(1, std::atoi(depth.c_str())));
    }
    const std::string entity_name = std::string(kPlayNode) + ch.topic;
    dds_qset_entity_name(qos, entity_name.c_str());
    const std::string ud = std::string("node=") + kPlayNode + ";";
    dds_qset_userdata(qos, ud.data(), ud.size());
    const dds_entity_t wr = dds_create_writer(participant, topic_->get(), qos, nullptr);
    dds_delete_qos(qos);
    writer_ = std::make_unique<Entity>(dds_check(wr, "create a writer for '" + ch.topic + "'"));
    sample_ = dds_alloc(type_.descriptor().m_size);
  }
  ~Player() { dds_sample_free(sample_, &type_.descriptor(), DDS_FREE_ALL); }
  Player(const Player&) = delete;
  Player& operator=(const Player&) = delete;

  const dds_topic_descriptor_t& descriptor() const { return type_.descriptor(); }
  dds_entity_t writer() const { return writer_->get(); }

  /// Publishes one recorded JSON message. Throws Error for a message that does not fit the type.
  void publish(std::string_view json_text) {
    const nlohmann::json j = nlohmann::json::parse(json_text, nullptr, false);
    if (j.is_discarded()) throw Error("a recorded message is not JSON: " + std::string(json_text.substr(0, 80)));
    struct Clear {
      Player& p;
      ~Clear() {
        dds_sample_free(p.sample_, &p.type_.descriptor(), DDS_FREE_CONTENTS);
        std::memset(p.sample_, 0, p.type_.descriptor().m_size);
      }
    } clear{*this};
    sample_from_json(printer_, j, sample_);
    dds_check(dds_write(writer_->get(), sample_), "write");
  }

 private:
  RecordedType type_;
  SamplePrinter printer_;
  std::unique_ptr<Entity> topic_;
  std::unique_ptr<Entity> writer_;  // destroyed before the topic
  void* sample_ = nullptr;
};

}  // namespace

int bag_record(const RecordOptions& o, Streams s) {
  const char* command = Recorder::kCommand;
  return run_command(command, s, [&] {
    if (o.all == !o.topics.empty()) throw UsageError("give either -a (every topic) or the topics to record");
    if (o.duration_s < 0.0 || !std::isfinite(o.duration_s)) throw UsageError("--duration must be positive");
    if (o.max_queued < 1) throw UsageError("--max-queued must be at least 1");
    const foxglove::Options fo = foxglove_options(o.conversion, "/odom");
    std::vector<TopicArg> topics;
    for (const std::string& t : o.topics) topics.emplace_back(t);
    ToolParticipant tool(o, command);
    Discovery discovery(tool.get());
    Recorder recorder(o, tool, discovery, s);
    recorder.set_foxglove_options(fo);

    // The named topics must have publishers within --wait (bad input otherwise: no file is left).
    std::vector<std::pair<std::string, std::vector<EndpointInfo>>> found;
    if (!o.all) {
      const dds_time_t deadline = dds_time() + to_duration(o.wait_s);
      for (const TopicArg& t : topics) {
        const double left_s = 1e-9 * static_cast<double>(std::max<dds_duration_t>(0, deadline - dds_time()));
        std::vector<EndpointInfo> pubs = wait_for_publishers(discovery, t, left_s);
        if (pubs.empty()) {
          throw UsageError("no publisher of '" + t.display + "' found on domain " + std::to_string(tool.domain()) +
                           " within " + seconds_text(o.wait_s) + " s");
        }
        // One topic name may match a tabv topic and a DDS topic of that name: take the first.
        const std::string dds_topic = pubs.front().dds_topic;
        pubs.erase(
            std::remove_if(pubs.begin(), pubs.end(), [&](const EndpointInfo& p) { return p.dds_topic != dds_topic; }),
            pubs.end());
        found.emplace_back(dds_topic, std::move(pubs));
      }
    } else {
      discovery.collect_until(dds_time() + to_duration(o.wait_s));
    }

    InterruptGuard interrupt;  // from here on, Ctrl-C finishes the file
    recorder.open(o.output.empty() ? default_bag_name() : o.output);
    if (o.all) {
      recorder.add_new_topics();
    } else {
      for (const auto& [dds_topic, pubs] : found) {
        if (!recorder.add(dds_topic, pubs)) return 1;
      }
    }
    const dds_time_t start = dds_time();
    const dds_time_t end = o.duration_s > 0.0 ? start + to_duration(o.duration_s) : DDS_NEVER;
    dds_time_t next_housekeeping = start + kHousekeepingPeriod;
    while (!g_interrupted) {
      recorder.drain();
      const dds_time_t now = dds_time();
      if (now >= end) break;
      if (now >= next_housekeeping) {
        recorder.check_losses();
        if (o.all) {
          discovery.poll();
          recorder.add_new_topics();
        }
        next_housekeeping = now + kHousekeepingPeriod;
      }
      recorder.wait_until(std::min(end, next_housekeeping));
    }
    return recorder.finish(1e-9 * static_cast<double>(dds_time() - start));
  });
}

int bag_info(const BagInfoOptions& o, Streams s) {
  const char* command = "tabv bag info";
  return run_command(command, s, [&] {
    std::unique_ptr<mcap::Reader> reader;
    try {
      reader = std::make_unique<mcap::Reader>(o.file);
    } catch (const mcap::FormatError& e) {
      throw UsageError(e.what());
    }
    const mcap::Statistics& st = reader->statistics();
    const double duration_s =
        st.message_count == 0 ? 0.0 : 1e-9 * static_cast<double>(st.message_end_time - st.message_start_time);
    char line[128];
    std::snprintf(line, sizeof line, "%.3f s", duration_s);
    s.out << "File:      " << o.file << '\n'
          << "Size:      " << size_text(reader->file_size()) << '\n'
          << "Library:   " << reader->library() << '\n'
          << "Duration:  " << line << '\n';
    if (st.message_count != 0) {
      s.out << "Start:     " << time_text(st.message_start_time) << '\n'
            << "End:       " << time_text(st.message_end_time) << '\n';
    }
    s.out << "Messages:  " << st.message_count << '\n'
          << "Chunks:    " << reader->chunk_indexes().size() << '\n'
          << "Channels:  " << reader->channels().size() << '\n';
    std::size_t topic_width = 5;
    std::size_t type_width = 4;
    for (const auto& [id, ch] : reader->channels()) {
      topic_width = std::max(topic_width, ch.topic.size());
      const auto schema = reader->schemas().find(ch.schema_id);
      if (schema != reader->schemas().end()) type_width = std::max(type_width, schema->second.name.size());
    }
    auto pad = [](const std::string& text, std::size_t width) {
      return text + std::string(width > text.size() ? width - text.size() : 0, ' ');
    };
    s.out << "  " << pad("topic", topic_width) << "  " << pad("type", type_width) << "  " << pad("messages", 9)
          << "  encoding  qos\n";
    for (const auto& [id, ch] : reader->channels()) {
      const auto schema = reader->schemas().find(ch.schema_id);
      const std::string type = schema != reader->schemas().end() ? schema->second.name : "(no schema)";
      const auto count = st.channel_message_counts.find(id);
      const std::string n = std::to_string(count == st.channel_message_counts.end() ? 0 : count->second);
      s.out << "  " << pad(ch.topic, topic_width) << "  " << pad(type, type_width) << "  "
            << std::string(n.size() < 9 ? 9 - n.size() : 0, ' ') << n << "  " << pad(ch.message_encoding, 8) << "  "
            << value_or(ch.metadata, meta::kReliability, "?") << ", " << value_or(ch.metadata, meta::kDurability, "?")
            << '\n';
    }
    s.out.flush();
    return 0;
  });
}

int bag_play(const PlayOptions& o, Streams s) {
  const char* command = "tabv bag play";
  return run_command(command, s, [&]() -> int {
    if (!(o.rate > 0.0) || !std::isfinite(o.rate)) throw UsageError("--rate must be positive");
    std::unique_ptr<mcap::Reader> reader;
    try {
      reader = std::make_unique<mcap::Reader>(o.file);
    } catch (const mcap::FormatError& e) {
      throw UsageError(e.what());
    }
    std::set<uint16_t> selected;
    for (const std::string& t : o.topics) {
      const TopicArg topic(t);
      bool found = false;
      for (const auto& [id, ch] : reader->channels()) {
        if (ch.topic == topic.display || ch.topic == t) {
          selected.insert(id);
          found = true;
        }
      }
      if (!found) throw UsageError(o.file + " has no topic '" + topic.display + "'");
    }
    if (o.topics.empty()) {
      for (const auto& [id, ch] : reader->channels()) selected.insert(id);
    }
    // Not marked as a tool: the played topics are the domain's topics, which echo and the
    // components must see (as `ros2 bag play` is a node).
    const ToolParticipant participant(o, kPlayNode, tabv::dds::kUserDataComponent);
    std::map<uint16_t, std::unique_ptr<Player>> players;
    for (const uint16_t id : selected) {
      const mcap::Channel& ch = reader->channels().at(id);
      try {
        players[id] = std::make_unique<Player>(participant.get(), ch);
      } catch (const UsageError& e) {
        throw UsageError(o.file + ": " + e.what());
      }
      s.out << command << ": publishing '" << ch.topic << "' (" << players[id]->descriptor().m_typename << ", "
            << value_or(ch.metadata, meta::kReliability, "") << ", " << value_or(ch.metadata, meta::kDurability, "")
            << ")" << std::endl;
    }
    InterruptGuard interrupt;
    // Let the subscriptions of the domain match the new writers before the first message.
    for (const dds_time_t until = dds_time() + to_duration(o.wait_s); !g_interrupted && dds_time() < until;) {
      dds_sleepfor(std::min<dds_duration_t>(DDS_MSECS(50), until - dds_time()));
    }
    uint64_t published = 0;
    do {
      const dds_time_t wall_start = dds_time();
      const uint64_t log_start = reader->statistics().message_start_time;
      reader->read_messages([&](const mcap::Message& m) {
        const auto it = players.find(m.channel_id);
        if (it == players.end()) return true;
        const double offset_ns = static_cast<double>(m.log_time - std::min(m.log_time, log_start)) / o.rate;
        const dds_time_t due = wall_start + static_cast<dds_duration_t>(offset_ns);
        for (dds_time_t now = dds_time(); !g_interrupted && now < due; now = dds_time()) {
          dds_sleepfor(std::min<dds_duration_t>(DDS_MSECS(100), due - now));
        }
        if (g_interrupted) return false;
        it->second->publish(m.data);
        ++published;
        return true;
      });
    } while (o.loop && !g_interrupted);
    for (const auto& [id, p] : players) dds_wait_for_acks(p->writer(), DDS_SECS(2));
    s.out << command << ": published " << published << " messages on " << players.size() << " topic(s)" << std::endl;
    return 0;
  });
}

int bag_foxglove(const BagFoxgloveOptions& o, Streams s) {
  const char* command = "tabv bag foxglove";
  return run_command(command, s, [&] {
    const foxglove::Options fo = foxglove_options(o.conversion, "");
    std::string out = o.output;
    if (out.empty()) {
      const std::string stem = o.file.size() > 5 && o.file.compare(o.file.size() - 5, 5, ".mcap") == 0
                                   ? o.file.substr(0, o.file.size() - 5)
                                   : o.file;
      out = stem + ".foxglove.mcap";
    }
    foxglove::ConvertSummary summary;
    try {
      summary = foxglove::convert_file(o.file, out, fo);
    } catch (const mcap::FormatError& e) {
      throw UsageError(e.what());
    } catch (const foxglove::InputError& e) {
      throw UsageError(e.what());
    }
    for (const auto& [topic, schema] : summary.outputs) {
      s.out << command << ": wrote '" << topic << "' (" << schema << ")" << '\n';
    }
    s.out << command << ": " << summary.raw_messages << " messages copied and " << summary.foxglove_messages
          << " Foxglove messages on " << summary.outputs.size() << " topic(s) written to " << out << std::endl;
    return 0;
  });
}

}  // namespace tabv::introspect
