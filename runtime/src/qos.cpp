#include "tabv/runtime/qos.hpp"

#include "tabv/runtime/error.hpp"

namespace tabv {

QosProfile QosProfile::by_name(const std::string& name) {
  if (name == "sensor") return sensor();
  if (name == "reliable") return reliable();
  if (name == "latched") return latched();
  throw Error("unknown QoS profile '" + name + "' (known: sensor, reliable, latched)");
}

dds_qos_t* QosProfile::to_dds() const {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos,
                       reliability == Reliability::kReliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_MSECS(100));
  dds_qset_durability(
      qos, durability == Durability::kTransientLocal ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, depth);
  return qos;
}

std::string QosProfile::to_string() const {
  return std::string(reliability == Reliability::kReliable ? "reliable" : "best_effort") + ", " +
         (durability == Durability::kTransientLocal ? "transient_local" : "volatile") + ", keep_last " +
         std::to_string(depth);
}

}  // namespace tabv
