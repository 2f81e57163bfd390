// Goal files: tabv::mission::parse_goal_yaml (tabv::Error), then the GoalSequencer the mission
// component builds from it (tabv::Error), started and fed the first goal's position.
#include <string>

#include "fuzz_input.hpp"
#include "tabv/config/error.hpp"
#include "tabv/mission/goal_sequencer.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    tabv::mission::GoalSequencer seq(tabv::mission::parse_goal_yaml(tabv::fuzz::text_of(data, size), "fuzz.yaml"));
    seq.start(0.0);
    for (int i = 0; i < 4 && seq.state() == tabv::mission::MissionState::kActive; ++i) {
      const tabv::mission::GoalSpec& g = seq.goal();
      seq.update(1.0 + i, g.position_m, g.heading_rad.value_or(0.0), i % 2 == 0);
    }
  } catch (const tabv::Error&) {
  }
  return 0;
}
