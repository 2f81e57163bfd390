// See sim_clock.hpp.
#include "sim_clock.hpp"

#include <algorithm>
#include <vector>

#include "tabv/runtime/dds.hpp"
#include "tabv/runtime/error.hpp"
#include "type_tree.hpp"

namespace tabv::introspect {

SimTime::SimTime(dds_entity_t participant, const EndpointInfo& clock_pub)
    : topic_(participant, clock_pub, kTypeLookupTimeout), type_(topic_.descriptor()) {
  try {
    field_ = type_.field("now_ns");
  } catch (const Error& e) {
    throw UsageError("'/clock' (" + type_.type_name() + ") is no tabv clock: " + e.what());
  }
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);  // matches any writer; only the newest matters
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
  reader_ = std::make_unique<Entity>(dds_create_reader(participant, topic_.topic(), qos, nullptr));
  dds_delete_qos(qos);
  dds_check(reader_->get(), "create a reader for '/clock'");
}

int64_t SimTime::now_ns() {
  for (;;) {
    dds::LoanedSamples batch(reader_->get(), 8);
    if (batch.size() == 0) break;
    for (int i = 0; i < batch.size(); ++i) {
      if (!batch.info(i).valid_data) continue;
      const uint8_t* p = locate(type_.type_tree(), field_, static_cast<const uint8_t*>(batch.sample(i)));
      if (p != nullptr) now_ns_ = std::max(now_ns_, load_signed(p, field_.node->size));
    }
  }
  return now_ns_;
}

void check_clock_option(const std::string& mode) {
  if (mode != "auto" && mode != "wall" && mode != "sim") {
    throw UsageError("--clock must be auto, wall or sim, not '" + mode + "'");
  }
}

std::unique_ptr<SimTime> open_clock(const std::string& mode, Discovery& discovery, ToolParticipant& tool,
                                    double wait_s) {
  check_clock_option(mode);
  if (mode == "wall") return nullptr;
  const TopicArg clock_topic("/clock");
  std::vector<EndpointInfo> clock_pubs = matching(discovery, clock_topic, true);
  if (clock_pubs.empty() && mode == "sim") clock_pubs = wait_for_publishers(discovery, clock_topic, wait_s);
  if (!clock_pubs.empty()) return std::make_unique<SimTime>(tool.get(), clock_pubs.front());
  if (mode == "sim") {
    throw UsageError("--clock sim: no publisher of '/clock' found on domain " + std::to_string(tool.domain()) +
                     " within " + seconds_text(wait_s) + " s");
  }
  return nullptr;
}

}  // namespace tabv::introspect
