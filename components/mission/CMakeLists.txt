# tabv::mission — missions: goal files and the goal sequencer (the mission component), trajectory
# files and the trajectory player (a scripted mission for demos, tests and benchmarks).
add_library(tabv_mission SHARED src/trajectory_file.cpp src/goal_sequencer.cpp)
add_library(tabv::mission ALIAS tabv_mission)
target_include_directories(tabv_mission PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tabv_mission PUBLIC tabv::model PRIVATE tabv::warnings)
tabv_add_gtest(test_mission LABEL mission
  SOURCES test/trajectory_file_test.cpp test/goal_sequencer_test.cpp
  LIBS tabv::mission)
# Two components: the goal sequencer (component.cpp) and the trajectory player.
tabv_add_component(tabv_mission_component SOURCES component.cpp LIBS tabv::mission tabv::model tabv::model_msgs)
tabv_add_component(tabv_trajectory_player SOURCES trajectory_player_component.cpp
  LIBS tabv::mission tabv::model tabv::model_msgs)

# Bad odometry at the component's checks, from a DDS participant of the test (issue 16).
tabv_add_gtest(test_mission_bad_input LABEL mission SOURCES test/mission_bad_input_test.cpp
  LIBS tabv::runtime tabv::msgs tabv::test_support)
target_include_directories(test_mission_bad_input PRIVATE ${PROJECT_SOURCE_DIR}/tests)
add_dependencies(test_mission_bad_input tabv_components)
