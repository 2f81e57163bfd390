#pragma once
/// What the introspection tools know about a domain: the participants and endpoints announced on
/// the DDS built-in topics (DCPSParticipant, DCPSPublication, DCPSSubscription), kept up to date
/// while the tool polls.
#include <dds/dds.h>

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace tabv::introspect {

using Guid = std::array<uint8_t, 16>;

/// "01.10.6f.…" (16 bytes, dot-separated hex), the GID format of `ros2 topic info -v`.
std::string format_gid(const Guid& guid);

/// The QoS fields the tools show and mirror.
struct QosSummary {
  dds_reliability_kind_t reliability = DDS_RELIABILITY_BEST_EFFORT;
  dds_durability_kind_t durability = DDS_DURABILITY_VOLATILE;
  dds_history_kind_t history = DDS_HISTORY_KEEP_LAST;
  int32_t depth = 1;
  dds_duration_t lifespan = DDS_INFINITY;
  dds_duration_t deadline = DDS_INFINITY;
  dds_liveliness_kind_t liveliness = DDS_LIVELINESS_AUTOMATIC;
  dds_duration_t lease_duration = DDS_INFINITY;
};
QosSummary summarize_qos(const dds_qos_t* qos);

struct ParticipantInfo {
  Guid key{};
  std::string name;       // entity name (a component's full name, e.g. "/talker")
  std::string user_data;  // e.g. "tabv:component"
};

struct EndpointInfo {
  Guid key{};
  Guid participant_key{};
  bool is_publication = false;
  std::string dds_topic;  // "rt/ping"
  std::string type_name;  // "tabv::msgs::Ping"
  std::string entity_name;
  std::string user_data;  // "node=/talker;"
  QosSummary qos;
  std::shared_ptr<dds_qos_t> raw_qos;         // full QoS copy
  std::shared_ptr<dds_typeinfo_t> type_info;  // null when not announced (local endpoints)
};

/// Value of `key` in user data of the form "key1=value1;key2=value2;" ("" when absent).
std::string user_data_value(const std::string& user_data, const std::string& key);

class Discovery {
 public:
  /// Creates readers of the built-in topics in `participant` (the tool's own participant, whose
  /// lifetime must exceed this object's).
  explicit Discovery(dds_entity_t participant);
  ~Discovery();
  Discovery(const Discovery&) = delete;
  Discovery& operator=(const Discovery&) = delete;

  /// Takes the pending discovery data.
  void poll();
  /// Waits up to `timeout` for discovery data, then takes it.
  void wait(dds_duration_t timeout);
  /// Keeps taking discovery data until `deadline` (absolute, dds_time()).
  void collect_until(dds_time_t deadline);

  /// Alive endpoints, excluding those of tool participants (user data "tabv:tool") and of the
  /// tool's own participant. Sorted by topic name.
  std::vector<const EndpointInfo*> endpoints() const;
  /// The alive endpoints on DDS topic `dds_topic` (same exclusions).
  std::vector<const EndpointInfo*> endpoints_of(const std::string& dds_topic) const;
  /// Alive participants other than the tool's own.
  std::vector<const ParticipantInfo*> participants() const;
  /// The participant with `key`, or null when it is unknown.
  const ParticipantInfo* participant(const Guid& key) const;

 private:
  bool is_excluded(const Guid& participant_key) const;
  void take_participants();
  void take_endpoints(dds_entity_t reader, bool publications);

  dds_entity_t participant_;
  dds_entity_t participants_reader_ = 0;
  dds_entity_t publications_reader_ = 0;
  dds_entity_t subscriptions_reader_ = 0;
  dds_entity_t waitset_ = 0;
  Guid self_{};
  std::map<Guid, ParticipantInfo> participants_;
  std::map<Guid, EndpointInfo> endpoints_;
};

}  // namespace tabv::introspect
