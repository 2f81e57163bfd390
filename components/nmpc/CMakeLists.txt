# NMPC tracking controller core (paper Sec. V-A): dense QP, real-time iteration, benchmark.
# The DDS component (component.cpp) is a thin adapter over tabv::nmpc.
add_library(tabv_nmpc STATIC
  src/dense_qp.cpp
  src/nmpc_params.cpp
  src/controller.cpp
  src/trajectory_reference.cpp
  src/hold_reference.cpp
  src/closed_loop.cpp
  src/scenarios.cpp
  src/benchmark.cpp
)
add_library(tabv::nmpc ALIAS tabv_nmpc)
target_include_directories(tabv_nmpc PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tabv_nmpc PUBLIC tabv::model Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE tabv::warnings)

tabv_add_gtest(test_nmpc_qp LABEL nmpc SOURCES test/test_dense_qp.cpp LIBS tabv::nmpc)

if(TABV_BUILD_BENCHMARKS)
  # A plain program (not Google Benchmark): closed-loop runs, JSON output; `tabv bench nmpc` wraps it.
  add_executable(bench_nmpc bench/bench_nmpc.cpp)
  target_link_libraries(bench_nmpc PRIVATE tabv::nmpc CLI11::CLI11 tabv::warnings)
endif()

tabv_add_gtest(test_nmpc_controller LABEL nmpc SOURCES test/test_controller.cpp test/test_contact_and_disturbance.cpp test/test_hold_reference.cpp LIBS tabv::nmpc TIMEOUT 300)
tabv_add_gtest(test_nmpc_no_allocation LABEL nmpc SOURCES test/test_no_allocation.cpp LIBS tabv::nmpc tabv::test_support)

# The DDS component (the only file with runtime/DDS code): build/lib/libtabv_nmpc_component.so.
tabv_add_component(tabv_nmpc_component SOURCES component.cpp LIBS tabv::nmpc tabv::model tabv::model_msgs)

# Bad input on each input of the component, from a DDS participant of the test (issue 16).
tabv_add_gtest(test_nmpc_bad_input LABEL nmpc SOURCES test/nmpc_bad_input_test.cpp
  LIBS tabv::model tabv::runtime tabv::msgs tabv::test_support)
target_include_directories(test_nmpc_bad_input PRIVATE ${PROJECT_SOURCE_DIR}/tests)
add_dependencies(test_nmpc_bad_input tabv_components)
