# Tests of tabv::introspect (label `tools`).
#  - tabv_introspect_printer_test: the generic sample printer on generated descriptors (tabv
#    messages and printer_types.idl), number/string formatting, rate statistics. No DDS traffic.
#  - tabv_introspect_bag_format_test: JSON of samples, JSON Schema, JSON back into samples, MCAP
#    files written, read back, cut and corrupted. No DDS traffic.
#  - tabv_introspect_commands_test: the commands end to end on a private domain/discovery tag,
#    with publishers in the test process and one in a separate process (type lookup over the wire).

# Test-only types: the tool itself never uses generated code, the tests do to publish samples.
idlc_generate(TARGET tabv_introspect_test_idl
  FILES printer_types.idl
  DEFAULT_EXTENSIBILITY final
  WARNINGS no-implicit-extensibility)

tabv_add_gtest(tabv_introspect_printer_test LABEL tools
  SOURCES sample_printer_test.cpp rate_stats_test.cpp
  LIBS tabv::introspect tabv::runtime tabv::msgs tabv_introspect_test_idl tabv::test_support)

tabv_add_gtest(tabv_introspect_bag_format_test LABEL tools
  SOURCES bag_format_test.cpp
  LIBS tabv::introspect tabv::runtime tabv::msgs tabv_introspect_test_idl nlohmann_json::nlohmann_json)

add_executable(tabv_introspect_test_publisher test_publisher.cpp)
set_target_properties(tabv_introspect_test_publisher PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
target_link_libraries(tabv_introspect_test_publisher PRIVATE tabv::runtime tabv::msgs tabv::warnings)

tabv_add_gtest(tabv_introspect_commands_test LABEL tools TIMEOUT 60
  SOURCES commands_test.cpp
  LIBS tabv::introspect tabv::runtime tabv::msgs tabv_introspect_test_idl tabv::test_support)
target_compile_definitions(tabv_introspect_commands_test PRIVATE
  TABV_INTROSPECT_TEST_PUBLISHER="$<TARGET_FILE:tabv_introspect_test_publisher>")
add_dependencies(tabv_introspect_commands_test tabv_introspect_test_publisher)
