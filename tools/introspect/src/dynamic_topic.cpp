#include "dynamic_topic.hpp"

#include "tabv/runtime/dds.hpp"
#include "tabv/runtime/error.hpp"

namespace tabv::introspect {

DynamicTopic::DynamicTopic(dds_entity_t participant, const EndpointInfo& endpoint, dds_duration_t timeout) {
  const std::string name = tabv::dds::from_dds_topic_name(endpoint.dds_topic);
  dds_typeinfo_t* local_info = nullptr;
  const dds_typeinfo_t* info = endpoint.type_info.get();
  if (info == nullptr) {
    // Endpoints of this process announce no type information on the built-in topics (Cyclone
    // 0.10), but their topic is known locally: borrow its type information.
    const dds_entity_t found =
        dds_find_topic(DDS_FIND_SCOPE_LOCAL_DOMAIN, participant, endpoint.dds_topic.c_str(), nullptr, 0);
    if (found > 0) {
      if (dds_get_typeinfo(found, &local_info) != DDS_RETCODE_OK) local_info = nullptr;
      dds_delete(found);
    }
    info = local_info;
  }
  if (info == nullptr) {
    throw Error("the publisher of '" + name + "' (type " + endpoint.type_name +
                ") announces no XTypes type information (was its type generated without type info?)");
  }
  const dds_return_t rc = dds_create_topic_descriptor(DDS_FIND_SCOPE_GLOBAL, participant, info, timeout, &descriptor_);
  if (local_info != nullptr) dds_free_typeinfo(local_info);
  if (rc != DDS_RETCODE_OK) {
    descriptor_ = nullptr;
    throw Error("cannot resolve type " + endpoint.type_name + " of '" + name + "': " + dds_strretcode(rc));
  }
  topic_ = dds_create_topic(participant, descriptor_, endpoint.dds_topic.c_str(), nullptr, nullptr);
  if (topic_ < 0) {
    const dds_return_t err = topic_;
    dds_delete_topic_descriptor(descriptor_);
    throw Error("cannot create topic '" + name + "' of type " + endpoint.type_name + ": " + dds_strretcode(err));
  }
}

DynamicTopic::~DynamicTopic() {
  dds_delete(topic_);
  dds_delete_topic_descriptor(descriptor_);
}

}  // namespace tabv::introspect
