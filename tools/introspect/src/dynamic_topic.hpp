#pragma once
/// A topic for a type known only from discovery: the publisher's XTypes type information is turned
/// into a topic descriptor at run time (type lookup over the network when needed), so the tools
/// read any topic without generated code.
#include <dds/dds.h>

#include <string>

#include "discovery.hpp"

namespace tabv::introspect {

class DynamicTopic {
 public:
  /// Creates, in `participant`, the topic `endpoint.dds_topic` with the endpoint's type. Type
  /// resolution waits at most `timeout`. Throws tabv::Error with a message naming the topic.
  DynamicTopic(dds_entity_t participant, const EndpointInfo& endpoint, dds_duration_t timeout);
  ~DynamicTopic();
  DynamicTopic(const DynamicTopic&) = delete;
  DynamicTopic& operator=(const DynamicTopic&) = delete;

  dds_entity_t topic() const { return topic_; }
  const dds_topic_descriptor_t& descriptor() const { return *descriptor_; }

 private:
  dds_entity_t topic_ = 0;
  dds_topic_descriptor_t* descriptor_ = nullptr;
};

}  // namespace tabv::introspect
