# Unit tests of the runtime (label: runtime) and the test-only component libraries they load.
add_library(tabv_test_no_symbol MODULE plugins/no_symbol.cpp)
add_library(tabv_test_bad_abi MODULE plugins/bad_abi.cpp)
target_link_libraries(tabv_test_bad_abi PRIVATE tabv::runtime)
tabv_add_component(tabv_test_odom_pub SOURCES plugins/odom_pub.cpp)
tabv_add_component(tabv_test_probe SOURCES plugins/probe.cpp)
tabv_add_component(tabv_test_hang SOURCES plugins/hang.cpp)
tabv_add_component(tabv_test_file_param SOURCES plugins/file_param.cpp)
add_dependencies(tabv_components tabv_test_no_symbol tabv_test_bad_abi)

tabv_add_gtest(test_runtime LABEL runtime
  SOURCES test_params.cpp test_names.cpp test_qos.cpp test_clock.cpp test_graph_load.cpp
          test_executor.cpp test_message.cpp test_dds_config.cpp test_rate_stats.cpp
  LIBS tabv::runtime tabv::test_support)
add_dependencies(test_runtime tabv_components)

# The rate statistics' recording does not allocate (its own binary: a counting operator new).
tabv_add_gtest(test_rate_stats_no_allocation LABEL runtime
  SOURCES test_rate_stats_no_allocation.cpp
  LIBS tabv::runtime tabv::test_support)
