#pragma once
/// DDS set-up shared by the runtime and the `tabv` tools: domain selection and the default
/// Cyclone DDS configuration (loopback only, multicast on lo, shared memory off).
///
/// Configuration precedence for a domain:
///  1. an explicit XML snippet (graph file `dds.config`), else
///  2. the CYCLONEDDS_URI environment variable if it is set (its files and XML fragments), else
///  3. the default below.
/// In every case the discovery tag from TABV_DDS_TAG is added after it when that variable is set,
/// so that tests running concurrently on one machine never see each other.
#include <dds/dds.h>

#include <cstdint>
#include <optional>
#include <string>

namespace tabv::dds {

/// Samples taken on loan (dds_take into null buffers) from a reader or one of its conditions,
/// returned to the reader when this object goes, also when the code using them throws. The one
/// place the runtime and the tools take samples.
///
///     dds::LoanedSamples batch(condition, reader, 16);
///     for (int i = 0; i < batch.size(); ++i)
///       if (batch.info(i).valid_data) use(*static_cast<const T*>(batch.sample(i)));
class LoanedSamples {
 public:
  static constexpr int kMaxBatch = 64;
  /// Takes at most `max` (<= kMaxBatch) samples from `entity` (the reader or a condition of it);
  /// `reader` is the reader the loan is returned to. A failed take is an empty batch.
  LoanedSamples(dds_entity_t entity, dds_entity_t reader, int max);
  /// Takes from a reader.
  LoanedSamples(dds_entity_t reader, int max) : LoanedSamples(reader, reader, max) {}
  ~LoanedSamples();
  LoanedSamples(const LoanedSamples&) = delete;
  LoanedSamples& operator=(const LoanedSamples&) = delete;

  /// Number of samples taken (0 when none or on a failed take).
  int size() const { return n_ > 0 ? n_ : 0; }
  const void* sample(int i) const { return samples_[i]; }
  void* sample(int i) { return samples_[i]; }
  const dds_sample_info_t& info(int i) const { return infos_[i]; }

 private:
  dds_entity_t reader_;
  void* samples_[kMaxBatch] = {nullptr};
  dds_sample_info_t infos_[kMaxBatch];
  int32_t n_ = 0;
};

/// The default configuration: loopback with multicast enabled on lo (plain `lo` switches to unicast
/// discovery and fails at the 11th process), shared memory off (no RouDi here), and larger
/// messages and socket buffers so that 230 kB point clouds pass without loss.
/// $TABV_DDS_INTERFACE replaces the loopback: a network interface's name (eth0: other hosts, and
/// applications with Cyclone's default configuration, which picks such an interface), or `auto`
/// for Cyclone's own choice. Throws tabv::Error for a name that is no interface here.
std::string default_config_xml();

/// The domain id to use: `cli` if given, else `graph` if given, else $TABV_DOMAIN_ID, else 0.
/// Throws tabv::Error for an id outside 0..232 or an unparsable environment value.
dds_domainid_t resolve_domain_id(std::optional<int> cli, std::optional<int> graph);

/// Creates the domain `id` with the configuration chosen as described above. Idempotent within a
/// process: a second call for the same id is a no-op. Returns the domain entity, or 0 when the
/// domain existed already. Throws tabv::Error, with the configuration, when Cyclone refuses it (a
/// CYCLONEDDS_URI file that does not exist).
dds_entity_t ensure_domain(dds_domainid_t id, const std::string& xml_override = "");

/// Sets TABV_DDS_TAG to "<prefix>-<pid>" unless it is set, before the first domain is created, so
/// that a benchmark's graphs never exchange samples with another graph on the same machine and domain.
void use_own_discovery_tag(const std::string& prefix);

/// Participant QoS user data that marks what a participant is: "tabv:component" for a component
/// (its entity name is the component's full name), "tabv:runtime", "tabv:tool".
constexpr const char* kUserDataComponent = "tabv:component";
constexpr const char* kUserDataRuntime = "tabv:runtime";
constexpr const char* kUserDataTool = "tabv:tool";

/// Creates a participant with entity name `name` and the given user-data marker.
dds_entity_t create_participant(dds_domainid_t id, const std::string& name, const char* userdata);

/// DDS topic name for a resolved tabv topic name: "/odom" -> "rt/odom" (the ROS 2 convention, so a
/// ROS 2 tool on the same domain could see the topic), and back.
std::string to_dds_topic_name(const std::string& tabv_name);
std::string from_dds_topic_name(const std::string& dds_name);

}  // namespace tabv::dds
