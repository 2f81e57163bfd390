#include "tabv/runtime/dds.hpp"

#include <net/if.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <mutex>
#include <set>

#include "tabv/runtime/error.hpp"

namespace tabv::dds {

LoanedSamples::LoanedSamples(dds_entity_t entity, dds_entity_t reader, int max) : reader_(reader) {
  const int want = max < 1 ? 1 : max > kMaxBatch ? kMaxBatch : max;
  n_ = dds_take(entity, samples_, infos_, static_cast<size_t>(want), static_cast<uint32_t>(want));
}

LoanedSamples::~LoanedSamples() {
  if (n_ > 0) dds_return_loan(reader_, samples_, n_);
}

namespace {
// $TABV_DDS_INTERFACE, "" when unset.
std::string interface_env() {
  const char* env = std::getenv("TABV_DDS_INTERFACE");
  return env == nullptr ? std::string() : std::string(env);
}

std::string interfaces_xml() {
  const std::string name = interface_env();
  if (name.empty() || name == "lo")
    return "<Interfaces><NetworkInterface name=\"lo\" multicast=\"true\"/></Interfaces>";
  if (name == "auto") return "";  // Cyclone's own choice, as an application with its default configuration
  // A Linux interface name (IFNAMSIZ - 1 characters at most) that exists here; checked here so that
  // a typo names the variable, not an XML error of Cyclone's.
  const bool well_formed = name.size() < IF_NAMESIZE && std::all_of(name.begin(), name.end(), [](char c) {
                             return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-' ||
                                    c == '.' || c == ':' || c == '@';
                           });
  if (!well_formed) throw Error("TABV_DDS_INTERFACE: '" + name + "' is not a network interface name");
  if (if_nametoindex(name.c_str()) == 0) {
    throw Error("TABV_DDS_INTERFACE: no network interface '" + name + "' on this machine (see `ip link`), or use auto");
  }
  return "<Interfaces><NetworkInterface name=\"" + name + "\"/></Interfaces>";
}
}  // namespace

std::string default_config_xml() {
  return "<General>" + interfaces_xml() +
         "<MaxMessageSize>65500B</MaxMessageSize>"
         "<FragmentSize>62000B</FragmentSize>"
         "</General>"
         "<Internal><SocketReceiveBufferSize min=\"default\" max=\"4MB\"/></Internal>"
         "<SharedMemory><Enable>false</Enable></SharedMemory>"
         // A participant that is not heard from for this long has left. Cyclone's default, 10 s,
         // is the lockstep's own timeout: a process killed with SIGKILL, or one whose goodbye
         // (sent once, over UDP) was lost, timed the lockstep out before it was seen to leave.
         "<Discovery><LeaseDuration>3 s</LeaseDuration></Discovery>";
}

namespace {
int parse_domain(const std::string& text, const std::string& source) {
  char* end = nullptr;
  long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0') {
    throw Error(source + ": domain id '" + text + "' is not an integer");
  }
  if (v < 0 || v > 232) {
    throw Error(source + ": domain id " + text +
                " is out of range 0..232 (Cyclone DDS maps it to port 7400 + 250 * id)");
  }
  return static_cast<int>(v);
}
}  // namespace

dds_domainid_t resolve_domain_id(std::optional<int> cli, std::optional<int> graph) {
  if (cli) return parse_domain(std::to_string(*cli), "--domain");
  if (graph) return parse_domain(std::to_string(*graph), "graph domain_id");
  if (const char* env = std::getenv("TABV_DOMAIN_ID"); env != nullptr && *env != '\0') {
    return parse_domain(env, "TABV_DOMAIN_ID");
  }
  return 0;
}

dds_entity_t ensure_domain(dds_domainid_t id, const std::string& xml_override) {
  static std::mutex mutex;
  static std::set<dds_domainid_t> created;
  std::lock_guard<std::mutex> lock(mutex);
  if (created.count(id) != 0) return 0;
  // Cyclone reads CYCLONEDDS_URI itself only when it is given no configuration; a domain created
  // here with a configuration string (the tag) must name the URI's files and fragments itself. The
  // string is Cyclone's list form: file names and XML fragments separated by commas, later ones
  // adding to earlier ones.
  std::string xml = xml_override;
  const char* uri = std::getenv("CYCLONEDDS_URI");
  const bool have_uri = uri != nullptr && *uri != '\0';
  if (have_uri && xml.empty() && !interface_env().empty()) {
    throw Error(
        "TABV_DDS_INTERFACE and CYCLONEDDS_URI are both set: CYCLONEDDS_URI replaces the default "
        "configuration, so name the interface in it (<General><Interfaces>)");
  }
  if (xml.empty()) xml = have_uri ? std::string(uri) : default_config_xml();
  if (const char* tag = std::getenv("TABV_DDS_TAG"); tag != nullptr && *tag != '\0') {
    xml += std::string(",<Discovery><Tag>") + tag + "</Tag></Discovery>";  // xml is never empty here
  }
  created.insert(id);
  dds_entity_t dom = dds_create_domain(id, xml.c_str());
  if (dom == DDS_RETCODE_PRECONDITION_NOT_MET) return 0;  // already exists (created elsewhere)
  dds_check(dom, "create DDS domain " + std::to_string(id) + " with configuration " + xml);
  return dom;
}

void use_own_discovery_tag(const std::string& prefix) {
  if (const char* tag = std::getenv("TABV_DDS_TAG"); tag != nullptr && *tag != '\0') return;
  setenv("TABV_DDS_TAG", (prefix + "-" + std::to_string(getpid())).c_str(), 1);
}

dds_entity_t create_participant(dds_domainid_t id, const std::string& name, const char* userdata) {
  ensure_domain(id);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_entity_name(qos, name.c_str());
  dds_qset_userdata(qos, userdata, std::char_traits<char>::length(userdata));
  dds_entity_t pp = dds_create_participant(id, qos, nullptr);
  dds_delete_qos(qos);
  return dds_check(pp, "create participant '" + name + "' on domain " + std::to_string(id));
}

std::string to_dds_topic_name(const std::string& tabv_name) {
  if (!tabv_name.empty() && tabv_name[0] == '/') return "rt" + tabv_name;
  return tabv_name;
}

std::string from_dds_topic_name(const std::string& dds_name) {
  if (dds_name.rfind("rt/", 0) == 0) return dds_name.substr(2);
  return dds_name;
}

}  // namespace tabv::dds
