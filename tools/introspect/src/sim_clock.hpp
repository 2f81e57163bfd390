#pragma once
// The clock of the domain for `topic delay` and `topic pub`'s `now`: its sim time from /clock
// (tabv::msgs::Clock's now_ns, read with the type its publisher announces), else the wall clock
// (system time, what the runtime's WallClock stamps).
#include <dds/dds.h>

#include <cstdint>
#include <memory>
#include <string>

#include "command_support.hpp"
#include "discovery.hpp"
#include "dynamic_topic.hpp"
#include "tabv/introspect/sample_printer.hpp"

namespace tabv::introspect {

/// The domain's sim time, from /clock (tabv::msgs::Clock's `now_ns`), read with the type its
/// publisher announces.
class SimTime {
 public:
  /// Throws UsageError when the clock's type has no now_ns.
  SimTime(dds_entity_t participant, const EndpointInfo& clock_pub);
  /// The newest sim time seen, -1 before the first.
  int64_t now_ns();

 private:
  DynamicTopic topic_;
  SamplePrinter type_;
  FieldPath field_;
  std::unique_ptr<Entity> reader_;
  int64_t now_ns_ = -1;
};

/// UsageError unless `mode` is auto, wall or sim (the --clock option).
void check_clock_option(const std::string& mode);

/// The clock `mode` chooses: the domain's /clock for "sim", and for "auto" when /clock has a
/// publisher in what `discovery` knows; nullptr for the wall clock. "sim" waits up to `wait_s` for
/// /clock's publisher, else throws UsageError.
std::unique_ptr<SimTime> open_clock(const std::string& mode, Discovery& discovery, ToolParticipant& tool,
                                    double wait_s);

}  // namespace tabv::introspect
