# Tests of tabv::introspect (label `tools`).
#  - tabv_introspect_printer_test: the generic sample printer on generated descriptors (tabv
#    messages and printer_types.idl), number/string formatting, rate statistics. No DDS traffic.
#  - tabv_introspect_bag_format_test: JSON of samples, JSON Schema, JSON back into samples, MCAP
#    files written, read back, cut and corrupted. No DDS traffic.
#  - tabv_introspect_foxglove_test: `tabv bag foxglove` on files written here, its output read with
#    @mcap/core (tests/bag/read_mcap.js) against references computed in the test. No DDS traffic.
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

# The occupancy reference is OctoMap's own list of occupied voxels (through tabv::mapping).
find_program(TABV_NODE_EXE node)
set(node_exe "${TABV_NODE_EXE}")
if(NOT TABV_NODE_EXE)
  set(node_exe "")
endif()
set(foxglove_test_libs tabv::introspect tabv::runtime tabv::msgs tabv::test_support nlohmann_json::nlohmann_json)
if(TARGET tabv::mapping)
  list(APPEND foxglove_test_libs tabv::mapping)
endif()
tabv_add_gtest(tabv_introspect_foxglove_test LABEL tools TIMEOUT 120
  SOURCES foxglove_test.cpp
  LIBS ${foxglove_test_libs})
target_include_directories(tabv_introspect_foxglove_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(tabv_introspect_foxglove_test PRIVATE TABV_NODE_EXE="${node_exe}"
  TABV_HAVE_MAPPING=$<BOOL:$<TARGET_EXISTS:tabv::mapping>>)
