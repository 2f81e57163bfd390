#include "discovery.hpp"

// Order matters: ddsi_typelib.h needs the QoS types of ddsi_xqos.h when compiled as C++.
// clang-format off
#include <dds/ddsi/ddsi_xqos.h>
#include <dds/ddsi/ddsi_typelib.h>
// clang-format on

#include <algorithm>
#include <cstdio>
#include <cstring>

#include "tabv/runtime/dds.hpp"
#include "tabv/runtime/error.hpp"

namespace tabv::introspect {

namespace {

constexpr int kBatch = 32;

Guid to_guid(const dds_guid_t& g) {
  Guid out;
  std::memcpy(out.data(), g.v, out.size());
  return out;
}

std::string entity_name(const dds_qos_t* qos) {
  char* name = nullptr;
  std::string out;
  if (qos != nullptr && dds_qget_entity_name(qos, &name) && name != nullptr) out = name;
  dds_free(name);
  return out;
}

std::string user_data(const dds_qos_t* qos) {
  void* value = nullptr;
  size_t size = 0;
  std::string out;
  if (qos != nullptr && dds_qget_userdata(qos, &value, &size) && value != nullptr) {
    out.assign(static_cast<const char*>(value), size);
  }
  dds_free(value);
  return out;
}

std::shared_ptr<dds_qos_t> copy_qos(const dds_qos_t* qos) {
  std::shared_ptr<dds_qos_t> out(dds_create_qos(), [](dds_qos_t* q) { dds_delete_qos(q); });
  if (qos != nullptr) dds_copy_qos(out.get(), qos);
  return out;
}

}  // namespace

std::string format_gid(const Guid& guid) {
  std::string out;
  char buf[4];
  for (std::size_t i = 0; i < guid.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%02x", guid[i]);
    if (i != 0) out += '.';
    out += buf;
  }
  return out;
}

QosSummary summarize_qos(const dds_qos_t* qos) {
  QosSummary s;
  if (qos == nullptr) return s;
  dds_duration_t max_blocking = 0;
  dds_qget_reliability(qos, &s.reliability, &max_blocking);
  dds_qget_durability(qos, &s.durability);
  dds_qget_history(qos, &s.history, &s.depth);
  dds_qget_lifespan(qos, &s.lifespan);
  dds_qget_deadline(qos, &s.deadline);
  dds_qget_liveliness(qos, &s.liveliness, &s.lease_duration);
  return s;
}

std::string user_data_value(const std::string& user_data, const std::string& key) {
  std::size_t pos = 0;
  while (pos < user_data.size()) {
    std::size_t end = user_data.find(';', pos);
    if (end == std::string::npos) end = user_data.size();
    const std::string item = user_data.substr(pos, end - pos);
    const std::size_t eq = item.find('=');
    if (eq != std::string::npos && item.compare(0, eq, key) == 0) return item.substr(eq + 1);
    pos = end + 1;
  }
  return "";
}

Discovery::Discovery(dds_entity_t participant) : participant_(participant) {
  dds_guid_t self;
  dds_check(dds_get_guid(participant_, &self), "get the tool participant's GUID");
  self_ = to_guid(self);
  participants_reader_ = dds_check(dds_create_reader(participant_, DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, nullptr, nullptr),
                                   "create a DCPSParticipant reader");
  publications_reader_ = dds_check(dds_create_reader(participant_, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr),
                                   "create a DCPSPublication reader");
  subscriptions_reader_ =
      dds_check(dds_create_reader(participant_, DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr, nullptr),
                "create a DCPSSubscription reader");
  waitset_ = dds_check(dds_create_waitset(participant_), "create a waitset");
  for (dds_entity_t rd : {participants_reader_, publications_reader_, subscriptions_reader_}) {
    const dds_entity_t cond = dds_check(dds_create_readcondition(rd, DDS_ANY_STATE), "create a read condition");
    dds_check(dds_waitset_attach(waitset_, cond, 0), "attach a read condition");
  }
}

Discovery::~Discovery() {
  // Deleting the readers also deletes their read conditions.
  dds_delete(waitset_);
  dds_delete(participants_reader_);
  dds_delete(publications_reader_);
  dds_delete(subscriptions_reader_);
}

void Discovery::poll() {
  take_participants();
  take_endpoints(publications_reader_, true);
  take_endpoints(subscriptions_reader_, false);
}

void Discovery::wait(dds_duration_t timeout) {
  if (timeout > 0) dds_waitset_wait(waitset_, nullptr, 0, timeout);
  poll();
}

void Discovery::collect_until(dds_time_t deadline) {
  poll();
  for (dds_time_t now = dds_time(); now < deadline; now = dds_time()) {
    dds_waitset_wait_until(waitset_, nullptr, 0, deadline);
    poll();
  }
}

void Discovery::take_participants() {
  for (;;) {
    dds::LoanedSamples batch(participants_reader_, kBatch);
    if (batch.size() == 0) return;
    for (int i = 0; i < batch.size(); ++i) {
      const auto* p = static_cast<const dds_builtintopic_participant_t*>(batch.sample(i));
      const Guid key = to_guid(p->key);
      if (batch.info(i).instance_state != DDS_IST_ALIVE) {
        participants_.erase(key);
      } else if (batch.info(i).valid_data) {
        ParticipantInfo info;
        info.key = key;
        info.name = entity_name(p->qos);
        info.user_data = user_data(p->qos);
        participants_[key] = std::move(info);
      }
    }
  }
}

void Discovery::take_endpoints(dds_entity_t reader, bool publications) {
  for (;;) {
    dds::LoanedSamples batch(reader, kBatch);
    if (batch.size() == 0) return;
    for (int i = 0; i < batch.size(); ++i) {
      auto* ep = static_cast<dds_builtintopic_endpoint_t*>(batch.sample(i));
      const Guid key = to_guid(ep->key);
      if (batch.info(i).instance_state != DDS_IST_ALIVE) {
        endpoints_.erase(key);
        continue;
      }
      if (!batch.info(i).valid_data) continue;
      EndpointInfo info;
      info.key = key;
      info.participant_key = to_guid(ep->participant_key);
      info.is_publication = publications;
      info.dds_topic = ep->topic_name != nullptr ? ep->topic_name : "";
      info.type_name = ep->type_name != nullptr ? ep->type_name : "";
      info.entity_name = entity_name(ep->qos);
      info.user_data = user_data(ep->qos);
      info.qos = summarize_qos(ep->qos);
      info.raw_qos = copy_qos(ep->qos);
      const dds_typeinfo_t* ti = nullptr;
      if (dds_builtintopic_get_endpoint_type_info(ep, &ti) == DDS_RETCODE_OK && ti != nullptr) {
        // `ti` points into the loaned sample: keep a copy.
        info.type_info.reset(ddsi_typeinfo_dup(ti), [](dds_typeinfo_t* t) { dds_free_typeinfo(t); });
      }
      endpoints_[key] = std::move(info);
    }
  }
}

bool Discovery::is_excluded(const Guid& participant_key) const {
  if (participant_key == self_) return true;
  const ParticipantInfo* p = participant(participant_key);
  return p != nullptr && p->user_data == tabv::dds::kUserDataTool;
}

std::vector<const EndpointInfo*> Discovery::endpoints() const {
  std::vector<const EndpointInfo*> out;
  for (const auto& [key, ep] : endpoints_) {
    if (!is_excluded(ep.participant_key)) out.push_back(&ep);
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const EndpointInfo* a, const EndpointInfo* b) { return a->dds_topic < b->dds_topic; });
  return out;
}

std::vector<const EndpointInfo*> Discovery::endpoints_of(const std::string& dds_topic) const {
  std::vector<const EndpointInfo*> out;
  for (const EndpointInfo* ep : endpoints()) {
    if (ep->dds_topic == dds_topic) out.push_back(ep);
  }
  return out;
}

std::vector<const ParticipantInfo*> Discovery::participants() const {
  std::vector<const ParticipantInfo*> out;
  for (const auto& [key, p] : participants_) {
    if (key != self_) out.push_back(&p);
  }
  return out;
}

const ParticipantInfo* Discovery::participant(const Guid& key) const {
  auto it = participants_.find(key);
  return it == participants_.end() ? nullptr : &it->second;
}

}  // namespace tabv::introspect
