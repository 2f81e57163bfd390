#include "tabv/mission/goal_sequencer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "tabv/config/error.hpp"

namespace tabv::mission {
namespace {

std::string error_of(const std::string& yaml) {
  try {
    parse_goal_yaml(yaml, "g.yaml");
  } catch (const Error& e) {
    return e.what();
  }
  return "<no error>";
}

const char* kThree = R"(
default_timeout_s: 10
goals:
  - {position_m: [5, 0, 0], modes: terrestrial, heading_rad: 1.5708, tolerance_m: 0.3, heading_tolerance_rad: 0.2}
  - {position_m: [5, 5, 1.5], modes: aerial, tolerance_m: 0.5, timeout_s: 3}
  - {position_m: [0, 5, 0]}
)";

TEST(GoalFile, ParsesEveryKey) {
  const GoalFile f = parse_goal_yaml(kThree, "g.yaml");
  ASSERT_EQ(f.goals.size(), 3u);
  EXPECT_EQ(f.on_unreachable, OnUnreachable::kSkip);
  EXPECT_DOUBLE_EQ(f.default_timeout_s, 10.0);
  EXPECT_EQ(f.goals[0].modes, GoalModes::kTerrestrial);
  ASSERT_TRUE(f.goals[0].heading_rad.has_value());
  EXPECT_DOUBLE_EQ(*f.goals[0].heading_rad, 1.5708);
  EXPECT_EQ(f.goals[1].position_m, Eigen::Vector3d(5, 5, 1.5));
  EXPECT_DOUBLE_EQ(*f.goals[1].timeout_s, 3.0);
  EXPECT_FALSE(f.goals[2].heading_rad.has_value());
  EXPECT_EQ(f.goals[2].modes, GoalModes::kAny);
  EXPECT_DOUBLE_EQ(f.goals[2].tolerance_m, 0.5);
}

TEST(GoalFile, BadFilesFailWithFileLineAndKey) {
  EXPECT_EQ(error_of("goals:\n  - {position_m: [1, 2, 0], mode: aerial}\n"),
            "g.yaml:2: key 'goals[0].mode' is unknown (known keys: position_m, heading_rad, modes, tolerance_m, "
            "heading_tolerance_rad, timeout_s)");
  EXPECT_EQ(error_of("goals:\n  - {position_m: [1, 2]}\n"),
            "g.yaml:2: key 'goals[0].position_m' expects a list of 3 numbers, got a list");
  EXPECT_EQ(error_of("goals:\n  - {position_m: [1, 2, 0], heading_rad: .nan}\n"),
            "g.yaml:2: key 'goals[0].heading_rad' must be finite, got nan");
  EXPECT_EQ(error_of("goals:\n  - {position_m: [1, 2, 0], modes: swim}\n"),
            "g.yaml:2: key 'goals[0].modes' expects any, terrestrial or aerial, got 'swim'");
  EXPECT_EQ(error_of("goals:\n  - {heading_rad: 0}\n"), "g.yaml:2: key 'goals[0].position_m' is required");
  EXPECT_EQ(error_of("goals: []\n"), "g.yaml:1: key 'goals' must list at least one goal");
  EXPECT_EQ(error_of("on_unreachable: retry\ngoals: [{position_m: [0, 0, 0]}]\n"),
            "g.yaml:1: key 'on_unreachable' expects skip or stop, got 'retry'");
  EXPECT_EQ(error_of("goals:\n  - {position_m: [1, 2, 0], tolerance_m: 0}\n"),
            "g.yaml:2: key 'goals[0].tolerance_m' = 0 is below its minimum 0.01 m");
  try {
    load_goal_file("/nonexistent/goals.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/goals.yaml: cannot open goal file");
  }
}

TEST(GoalSequencer, GoalsAdvanceInOrderOnArrival) {
  GoalSequencer s(parse_goal_yaml(kThree, "g.yaml"));
  EXPECT_EQ(s.state(), MissionState::kWaiting);
  EXPECT_EQ(s.update(0.0, Eigen::Vector3d(5, 0, 0.12), 1.5708, true), GoalEvent::kNone);  // not started
  EXPECT_EQ(s.start(1.0), GoalEvent::kStarted);
  EXPECT_EQ(s.goal_id(), 1u);
  EXPECT_EQ(s.current(), 0u);
  // Far away: nothing; the distance is the xy distance for a terrestrial goal.
  EXPECT_EQ(s.update(2.0, Eigen::Vector3d(1, 0, 0.12), 0.0, true), GoalEvent::kNone);
  EXPECT_NEAR(s.distance_m(), 4.0, 1e-12);
  // At the position but heading off by 0.5 rad (> 0.2): not yet.
  EXPECT_EQ(s.update(3.0, Eigen::Vector3d(4.9, 0.1, 0.12), 1.0708, true), GoalEvent::kNone);
  // Within 0.3 m and 0.2 rad, the heading wrapped by 2 pi: reached.
  EXPECT_EQ(s.update(4.0, Eigen::Vector3d(4.9, 0.1, 0.12), 1.6 - 2.0 * M_PI, true), GoalEvent::kReached);
  EXPECT_EQ(s.current(), 1u);
  EXPECT_EQ(s.goal_id(), 2u);
  EXPECT_EQ(s.reached(), 1);
  // The aerial goal is judged in 3-D: right below it in the air is 1 m off.
  EXPECT_EQ(s.update(5.0, Eigen::Vector3d(5, 5, 0.5), 0.0, false), GoalEvent::kNone);
  EXPECT_NEAR(s.distance_m(), 1.0, 1e-12);
  EXPECT_EQ(s.update(5.5, Eigen::Vector3d(5, 5, 1.2), 0.0, false), GoalEvent::kReached);
  // The last goal (no heading): reached on the ground in xy.
  EXPECT_EQ(s.update(6.0, Eigen::Vector3d(0.2, 5.1, 0.12), 3.0, true), GoalEvent::kFinished);
  EXPECT_EQ(s.state(), MissionState::kDone);
  EXPECT_EQ(s.reached(), 3);
  EXPECT_EQ(s.update(7.0, Eigen::Vector3d(0, 0, 0), 0.0, true), GoalEvent::kNone);
}

TEST(GoalSequencer, UnreachableGoalIsSkippedAfterItsTimeout) {
  GoalSequencer s(parse_goal_yaml(kThree, "g.yaml"));
  s.start(0.0);
  s.update(1.0, Eigen::Vector3d(5, 0, 0.12), 1.5708, true);  // goal 0 reached at t = 1
  ASSERT_EQ(s.current(), 1u);
  // Goal 1 has timeout_s 3: still active at 1 + 3, unreachable just after.
  EXPECT_EQ(s.update(4.0, Eigen::Vector3d(0, 0, 0.12), 0.0, true), GoalEvent::kNone);
  EXPECT_EQ(s.update(4.01, Eigen::Vector3d(0, 0, 0.12), 0.0, true), GoalEvent::kUnreachable);
  EXPECT_EQ(s.current(), 2u);
  EXPECT_EQ(s.unreachable(), 1);
  EXPECT_EQ(s.state(), MissionState::kActive);
  // Goal 2 uses default_timeout_s = 10.
  EXPECT_EQ(s.update(14.0, Eigen::Vector3d(0, 0, 0.12), 0.0, true), GoalEvent::kNone);
  EXPECT_EQ(s.update(14.02, Eigen::Vector3d(0, 0, 0.12), 0.0, true), GoalEvent::kFinished);
  EXPECT_EQ(s.state(), MissionState::kDone);
  EXPECT_EQ(s.reached(), 1);
  EXPECT_EQ(s.unreachable(), 2);
}

TEST(GoalSequencer, UnreachableGoalStopsTheMissionWhenConfigured) {
  GoalFile f = parse_goal_yaml(kThree, "g.yaml");
  f.on_unreachable = OnUnreachable::kStop;
  GoalSequencer s(f);
  s.start(0.0);
  EXPECT_EQ(s.update(10.5, Eigen::Vector3d(0, 0, 0.12), 0.0, true), GoalEvent::kStopped);
  EXPECT_EQ(s.state(), MissionState::kStopped);
  EXPECT_EQ(s.current(), 0u);
  EXPECT_EQ(s.update(11.0, Eigen::Vector3d(5, 0, 0.12), 1.5708, true), GoalEvent::kNone);
}

TEST(GoalSequencer, NonFinitePosesAreIgnored) {
  GoalSequencer s(parse_goal_yaml(kThree, "g.yaml"));
  s.start(0.0);
  EXPECT_EQ(s.update(1.0, Eigen::Vector3d(NAN, 0, 0), 0.0, true), GoalEvent::kNone);
  EXPECT_EQ(s.update(1.0, Eigen::Vector3d(5, 0, 0), INFINITY, true), GoalEvent::kNone);
  EXPECT_EQ(s.update(NAN, Eigen::Vector3d(5, 0, 0), 1.5708, true), GoalEvent::kNone);
  EXPECT_EQ(s.current(), 0u);
  EXPECT_EQ(s.reached(), 0);
}

TEST(GoalSequencer, InvalidFilesAreRejectedByTheConstructor) {
  GoalFile f;
  EXPECT_THROW(GoalSequencer{f}, Error);  // no goals
  f.goals.resize(1);
  f.goals[0].tolerance_m = -1.0;
  EXPECT_THROW(GoalSequencer{f}, Error);
}

}  // namespace
}  // namespace tabv::mission
