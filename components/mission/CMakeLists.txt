# tabv::mission — scripted missions: trajectory files, and the trajectory player component.
add_library(tabv_mission SHARED src/trajectory_file.cpp)
add_library(tabv::mission ALIAS tabv_mission)
target_include_directories(tabv_mission PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tabv_mission PUBLIC tabv::model PRIVATE tabv::warnings)
tabv_add_gtest(test_mission LABEL mission SOURCES test/trajectory_file_test.cpp LIBS tabv::mission)
tabv_add_component(tabv_trajectory_player SOURCES component.cpp LIBS tabv::mission tabv::model tabv::model_msgs)
