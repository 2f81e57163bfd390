#pragma once
/// QoS profiles, ROS-like names. Both sides of a topic set their QoS explicitly (Cyclone's reader
/// default is best-effort, its writer default reliable; notes §4).
#include <dds/dds.h>

#include <string>

namespace tabv {

enum class Reliability { kBestEffort, kReliable };
enum class Durability { kVolatile, kTransientLocal };

struct QosProfile {
  Reliability reliability = Reliability::kReliable;
  Durability durability = Durability::kVolatile;
  int depth = 10;  ///< KEEP_LAST depth, >= 1

  /// Sensor streams: best effort, keep the 5 newest.
  static QosProfile sensor() { return {Reliability::kBestEffort, Durability::kVolatile, 5}; }
  /// Commands, trajectories, large clouds: reliable, keep the 10 newest.
  static QosProfile reliable() { return {Reliability::kReliable, Durability::kVolatile, 10}; }
  /// Maps and other state a late subscriber must get: reliable, transient-local, keep 1.
  static QosProfile latched() { return {Reliability::kReliable, Durability::kTransientLocal, 1}; }

  /// Profile by name ("sensor", "reliable", "latched"); throws tabv::Error for another name.
  static QosProfile by_name(const std::string& name);

  /// A new dds_qos_t (caller deletes it with dds_delete_qos).
  dds_qos_t* to_dds() const;
  std::string to_string() const;
  bool operator==(const QosProfile& o) const {
    return reliability == o.reliability && durability == o.durability && depth == o.depth;
  }
};

}  // namespace tabv
