# tabv::indi — INDI inner loop (paper Sec. V-B, eqs. 34-37) and rotor allocation: a plain library
# without DDS; the component adapter (component.cpp) is a thin layer over it.
add_library(tabv_indi STATIC
  src/low_pass_filter.cpp
  src/indi_params.cpp
  src/indi.cpp
)
add_library(tabv::indi ALIAS tabv_indi)
target_include_directories(tabv_indi PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tabv_indi PUBLIC tabv::model Eigen3::Eigen PRIVATE tabv::warnings)

tabv_add_gtest(test_indi LABEL indi
  SOURCES
    test/low_pass_filter_test.cpp
    test/indi_params_test.cpp
    test/indi_test.cpp
  LIBS tabv::indi tabv::test_support)

tabv_add_benchmark(bench_indi SOURCES bench/bench_indi.cpp LIBS tabv::indi)

# Closed loop with the MuJoCo plant (tabv::sim).
tabv_add_gtest(test_indi_closed_loop LABEL indi
  SOURCES test/indi_closed_loop_test.cpp
  LIBS tabv::indi tabv::sim
  TIMEOUT 300)

# The DDS component (the only file with runtime/DDS code): build/lib/libtabv_indi_component.so.
tabv_add_component(tabv_indi_component SOURCES component.cpp LIBS tabv::indi tabv::model tabv::model_msgs)

# Bad input on each input of the component, from a DDS participant of the test (issue 16).
tabv_add_gtest(test_indi_bad_input LABEL indi SOURCES test/indi_bad_input_test.cpp
  LIBS tabv::model tabv::runtime tabv::msgs tabv::test_support)
target_include_directories(test_indi_bad_input PRIVATE ${PROJECT_SOURCE_DIR}/tests)
add_dependencies(test_indi_bad_input tabv_components)
