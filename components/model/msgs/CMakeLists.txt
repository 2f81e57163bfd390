# tabv::model_msgs — model types <-> IDL messages, for component adapters only (the model library
# itself stays free of DDS).
add_library(tabv_model_msgs SHARED src/msg_conversions.cpp src/msg_checks.cpp)
add_library(tabv::model_msgs ALIAS tabv_model_msgs)
target_include_directories(tabv_model_msgs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tabv_model_msgs PUBLIC tabv::model tabv::msgs PRIVATE tabv::runtime tabv::warnings)
tabv_add_gtest(test_model_msgs LABEL model SOURCES test/msg_conversions_test.cpp LIBS tabv::model_msgs tabv::runtime)
