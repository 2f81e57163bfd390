// `tabv topic pub TOPIC VALUES`: publishes a message of a type known only from discovery (the
// XTypes type information of an endpoint of the topic), its fields given in YAML, like `ros2
// topic pub`. A field that the type does not have, or a value of the wrong type, is bad input
// (exit 2) naming the field. An int64 field given as the plain word `now` (e.g. header.stamp_ns) is
// stamped at each publish with the domain's sim time (/clock) or the wall clock (--clock).
#include <yaml-cpp/yaml.h>

#include <dds/dds.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <vector>

#include "command_support.hpp"
#include "commands_impl.hpp"
#include "discovery.hpp"
#include "dynamic_topic.hpp"
#include "sim_clock.hpp"
#include "tabv/introspect/sample_json.hpp"
#include "tabv/introspect/sample_printer.hpp"
#include "tabv/runtime/dds.hpp"
#include "tabv/runtime/error.hpp"
#include "tabv/runtime/qos.hpp"
#include "type_tree.hpp"

namespace tabv::introspect {

namespace {

constexpr const char* kCommand = "tabv topic pub";
constexpr const char* kPubNode = "/tabv_topic_pub";

/// A plain YAML scalar as JSON the way YAML 1.2's core schema reads it: null, booleans, integers,
/// floats (also .inf, .nan), else a string. A quoted scalar is always a string.
nlohmann::json scalar_json(const YAML::Node& n) {
  const std::string& v = n.Scalar();
  if (n.Tag() == "!") return v;  // quoted
  static const std::regex kNull("~|null|Null|NULL");
  static const std::regex kTrue("true|True|TRUE");
  static const std::regex kFalse("false|False|FALSE");
  static const std::regex kInt("[-+]?[0-9]+");
  static const std::regex kFloat(R"([-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?)");
  static const std::regex kInf(R"([-+]?\.(inf|Inf|INF))");
  static const std::regex kNan(R"(\.(nan|NaN|NAN))");
  if (v.empty() || std::regex_match(v, kNull)) return nullptr;
  if (std::regex_match(v, kTrue)) return true;
  if (std::regex_match(v, kFalse)) return false;
  if (std::regex_match(v, kInt)) {
    errno = 0;
    if (v[0] == '-') {
      const long long x = std::strtoll(v.c_str(), nullptr, 10);
      if (errno == 0) return static_cast<int64_t>(x);
    } else {
      const unsigned long long x = std::strtoull(v.c_str(), nullptr, 10);
      if (errno == 0) return static_cast<uint64_t>(x);
    }
    return v;  // out of 64-bit range: a string, which the integer field rejects by name
  }
  if (std::regex_match(v, kFloat)) return std::strtod(v.c_str(), nullptr);
  if (std::regex_match(v, kInf)) return v[0] == '-' ? "-Infinity" : "Infinity";  // sample_json's spelling
  if (std::regex_match(v, kNan)) return "NaN";
  return v;
}

nlohmann::json to_json(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map: {
      nlohmann::json j = nlohmann::json::object();
      for (const auto& kv : n) j[kv.first.Scalar()] = to_json(kv.second);
      return j;
    }
    case YAML::NodeType::Sequence: {
      nlohmann::json j = nlohmann::json::array();
      for (const auto& e : n) j.push_back(to_json(e));
      return j;
    }
    case YAML::NodeType::Scalar:
      return scalar_json(n);
    default:
      return nullptr;
  }
}

/// The message's fields from the command line: a YAML map (empty: every field zero).
nlohmann::json parse_values(const std::string& text) {
  YAML::Node node;
  try {
    node = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw UsageError("cannot parse the values as YAML: " + e.msg + " (line " + std::to_string(e.mark.line + 1) +
                     ", column " + std::to_string(e.mark.column + 1) + ")");
  }
  if (node.IsNull()) return nlohmann::json::object();
  if (!node.IsMap()) throw UsageError("the values must be a YAML map of field: value, e.g. '{seq: 3}'");
  return to_json(node);
}

/// The writer's QoS: a named profile, else what the topic's publishers use (reliable and
/// transient-local when all are), else one every subscription matches.
dds_qos_t* writer_qos(const std::string& profile, const std::vector<EndpointInfo>& pubs,
                      const std::vector<EndpointInfo>& subs) {
  if (!profile.empty()) {
    try {
      return QosProfile::by_name(profile).to_dds();
    } catch (const Error& e) {
      throw UsageError(std::string("--qos: ") + e.what());
    }
  }
  QosProfile q = QosProfile::reliable();
  if (!pubs.empty()) {
    const QosChoice c = choose_qos(pubs);
    q.reliability = c.reliable ? Reliability::kReliable : Reliability::kBestEffort;
    q.durability = c.transient_local ? Durability::kTransientLocal : Durability::kVolatile;
    q.depth = c.depth == 0 ? 10 : c.depth;
  } else {
    for (const EndpointInfo& r : subs) {
      if (r.qos.durability != DDS_DURABILITY_VOLATILE) q.durability = Durability::kTransientLocal;
    }
  }
  return q.to_dds();
}

/// The values that are the string "now", with their member paths ("header.stamp_ns", "pieces[0].x").
void find_now(nlohmann::json& j, const std::string& path, std::vector<std::pair<std::string, nlohmann::json*>>* out) {
  if (j.is_string() && j.get_ref<const std::string&>() == "now") out->emplace_back(path, &j);
  if (j.is_object()) {
    for (auto& [key, value] : j.items()) find_now(value, path.empty() ? key : path + "." + key, out);
  }
  if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) find_now(j[i], path + "[" + std::to_string(i) + "]", out);
  }
}

/// The int64 fields of `type` that `values` gives as `now` (set to 0 in `values`, to be stamped at
/// each publish). A string field keeps the text "now"; another kind is bad input naming the field.
std::vector<FieldPath> now_fields(const SamplePrinter& type, nlohmann::json* values) {
  std::vector<std::pair<std::string, nlohmann::json*>> found;
  find_now(*values, "", &found);
  std::vector<FieldPath> out;
  for (const auto& [path, value] : found) {
    FieldPath f;
    try {
      f = type.field(path);
    } catch (const Error&) {
      continue;  // no such member: sample_from_json names it
    }
    const Kind kind = f.node->kind;
    if (kind == Kind::kString || kind == Kind::kBoundedString) continue;
    if (kind != Kind::kInt64) {
      const std::string idl = idl_name(kind);
      throw UsageError("field '" + path + "': now stamps int64 fields (nanoseconds), not " +
                       (idl.empty() ? std::string("this member") : idl));
    }
    *value = 0;
    out.push_back(std::move(f));
  }
  return out;
}

/// Writes `now_ns` into each of `fields` of `sample`.
void stamp(const SamplePrinter& type, const std::vector<FieldPath>& fields, int64_t now_ns, void* sample) {
  for (const FieldPath& f : fields) {
    const uint8_t* p = locate(type.type_tree(), f, static_cast<const uint8_t*>(sample));
    if (p != nullptr) std::memcpy(const_cast<uint8_t*>(p), &now_ns, sizeof now_ns);
  }
}

/// Frees a sample's contents at scope exit (sample_from_json allocates strings and sequences).
struct OwnedSample {
  const dds_topic_descriptor_t& desc;
  void* sample;
  explicit OwnedSample(const dds_topic_descriptor_t& d) : desc(d), sample(dds_alloc(d.m_size)) {}
  ~OwnedSample() { dds_sample_free(sample, &desc, DDS_FREE_ALL); }
  OwnedSample(const OwnedSample&) = delete;
  OwnedSample& operator=(const OwnedSample&) = delete;
};

}  // namespace

int topic_pub(const PubOptions& o, Streams s) {
  return run_command(kCommand, s, [&] {
    if (!(o.rate_hz > 0.0) || !std::isfinite(o.rate_hz)) throw UsageError("--rate must be positive");
    if (o.times < 0) throw UsageError("--times must not be negative");
    const int times = o.once ? 1 : o.times;
    check_clock_option(o.clock);
    nlohmann::json values = parse_values(o.values);
    const TopicArg topic(o.topic);
    // A component participant, so that echo and other tools see the publisher.
    ToolParticipant tool(o, kPubNode, tabv::dds::kUserDataComponent);
    Discovery discovery(tool.get());
    // The type comes from an endpoint of the topic: a publisher, else a subscription.
    const dds_time_t deadline = dds_time() + to_duration(o.wait_s);
    discovery.poll();
    std::vector<EndpointInfo> pubs = matching(discovery, topic, true);
    std::vector<EndpointInfo> subs = matching(discovery, topic, false);
    while (pubs.empty() && subs.empty() && dds_time() < deadline) {
      discovery.wait(std::min<dds_duration_t>(deadline - dds_time(), DDS_MSECS(50)));
      pubs = matching(discovery, topic, true);
      subs = matching(discovery, topic, false);
    }
    if (pubs.empty() && subs.empty()) {
      throw UsageError("no publisher or subscription of '" + topic.display + "' found on domain " +
                       std::to_string(tool.domain()) + " within " + seconds_text(o.wait_s) +
                       " s (the type comes from them)");
    }
    const EndpointInfo& typed = pubs.empty() ? subs.front() : pubs.front();
    DynamicTopic dynamic(tool.get(), typed, kTypeLookupTimeout);
    const SamplePrinter type(dynamic.descriptor());
    const std::vector<FieldPath> stamped = now_fields(type, &values);
    OwnedSample sample(dynamic.descriptor());
    try {
      sample_from_json(type, values, sample.sample);
    } catch (const Error& e) {
      throw UsageError(std::string(e.what()) + " (type " + type.type_name() + ")");
    }
    dds_qos_t* qos = writer_qos(o.qos, pubs, subs);
    const std::string entity_name = std::string(kPubNode) + topic.display;
    dds_qset_entity_name(qos, entity_name.c_str());
    const std::string ud = std::string("node=") + kPubNode + ";";
    dds_qset_userdata(qos, ud.data(), ud.size());
    const Entity writer(dds_create_writer(tool.get(), dynamic.topic(), qos, nullptr));
    dds_delete_qos(qos);
    dds_check(writer.get(), "create a writer for '" + topic.display + "'");

    // `now`: the domain's clock, read at each publish (its first value awaited within --wait).
    std::unique_ptr<SimTime> sim;
    if (!stamped.empty()) {
      discovery.poll();  // what was discovered while the type was resolved (/clock's publisher)
      sim = open_clock(o.clock, discovery, tool, o.wait_s);
    }
    auto clock_ns = [&]() -> int64_t {
      if (!sim) return dds_time();  // system time, as the runtime's WallClock
      for (const dds_time_t until = dds_time() + to_duration(o.wait_s); sim->now_ns() < 0 && dds_time() < until;) {
        dds_sleepfor(DDS_MSECS(5));
      }
      const int64_t t = sim->now_ns();
      if (t < 0) throw Error("no value of '/clock' within " + seconds_text(o.wait_s) + " s to stamp `now` with");
      return t;
    };

    InterruptGuard interrupt;
    // Writes before a subscription matched are lost (volatile): wait for the known ones.
    const auto wanted = static_cast<uint32_t>(subs.size());
    for (dds_publication_matched_status_t st{};
         !g_interrupted && dds_time() < deadline + to_duration(o.wait_s) &&
         dds_get_publication_matched_status(writer.get(), &st) == DDS_RETCODE_OK && st.current_count < wanted;) {
      dds_sleepfor(DDS_MSECS(10));
    }
    if (!stamped.empty()) stamp(type, stamped, clock_ns(), sample.sample);  // the first write's, shown
    std::string json;
    append_json(type, sample.sample, json);
    s.out << kCommand << ": publishing " << type.type_name() << " on '" << topic.display << "': " << json << std::endl;
    const auto period = static_cast<dds_duration_t>(1e9 / o.rate_hz);
    dds_time_t next = dds_time();
    for (int n = 1; !g_interrupted && (times == 0 || n <= times); ++n) {
      if (!stamped.empty() && n > 1) stamp(type, stamped, clock_ns(), sample.sample);
      dds_check(dds_write(writer.get(), sample.sample), "write on '" + topic.display + "'");
      s.out << "publishing #" << n << std::endl;
      if (times != 0 && n == times) break;
      next += period;
      for (dds_time_t now = dds_time(); !g_interrupted && now < next; now = dds_time()) {
        dds_sleepfor(std::min<dds_duration_t>(DDS_MSECS(100), next - now));
      }
    }
    dds_wait_for_acks(writer.get(), DDS_SECS(2));
    return 0;
  });
}

}  // namespace tabv::introspect
