# tabv::model — vehicle parameters, unified bimodal dynamics, allocation, differential flatness,
# trajectory reference (paper Sec. III). A plain library: no DDS, no runtime.
add_library(tabv_model SHARED
  src/vehicle_params.cpp
  src/allocation.cpp
  src/dynamics.cpp
  src/flatness.cpp
  src/trajectory.cpp
)
add_library(tabv::model ALIAS tabv_model)
target_include_directories(tabv_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tabv_model PUBLIC Eigen3::Eigen tabv::config PRIVATE tabv::warnings)

if(TABV_BUILD_TESTS)
  tabv_add_gtest(test_model LABEL model
    SOURCES
      test/vehicle_params_test.cpp
      test/allocation_test.cpp
      test/dynamics_test.cpp
      test/flatness_test.cpp
      test/trajectory_test.cpp
      test/no_allocation_test.cpp
    LIBS tabv::model tabv::test_support)
endif()

tabv_add_benchmark(bench_model SOURCES bench/bench_model.cpp LIBS tabv::model)
add_subdirectory(msgs)  # model <-> message conversions for the component adapters
