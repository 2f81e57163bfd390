# Graph-level and end-to-end tests: they run build/bin/tabv as a user would.
tabv_add_gtest(test_graph_e2e LABEL runtime TIMEOUT 120
  SOURCES test_graph_e2e.cpp
  LIBS tabv::runtime tabv::test_support)
target_compile_definitions(test_graph_e2e PRIVATE TABV_EXE="$<TARGET_FILE:tabv>")
add_dependencies(test_graph_e2e tabv tabv_components)

tabv_add_gtest(test_cli_errors LABEL tools TIMEOUT 120
  SOURCES test_cli_errors.cpp
  LIBS tabv::runtime tabv::test_support)
target_compile_definitions(test_cli_errors PRIVATE TABV_EXE="$<TARGET_FILE:tabv>")
add_dependencies(test_cli_errors tabv tabv_components)

# The control loop through the graph (needs the sim, nmpc, indi and mission components).
if(TARGET tabv_sim_component AND TARGET tabv_nmpc_component AND TARGET tabv_indi_component AND TARGET tabv_trajectory_player)
  tabv_add_gtest(test_closed_loop LABEL graph TIMEOUT 180
    SOURCES test_closed_loop.cpp
    LIBS tabv::runtime tabv::test_support)
  add_dependencies(test_closed_loop tabv_components)
endif()

# A lockstep timeout ends `tabv run` with status 1 (needs the simulator).
if(TARGET tabv_sim_component)
  tabv_add_gtest(test_run_lockstep LABEL graph TIMEOUT 120
    SOURCES test_run_lockstep.cpp
    LIBS tabv::test_support)
  target_compile_definitions(test_run_lockstep PRIVATE TABV_EXE="$<TARGET_FILE:tabv>")
  add_dependencies(test_run_lockstep tabv tabv_components)
endif()

# `tabv run --realtime` reports the loops' rates of the hover graph (needs the control loop's components).
if(TARGET tabv_sim_component AND TARGET tabv_nmpc_component AND TARGET tabv_indi_component AND TARGET tabv_trajectory_player)
  tabv_add_gtest(test_run_realtime LABEL graph TIMEOUT 180
    SOURCES test_run_realtime.cpp
    LIBS tabv::test_support nlohmann_json::nlohmann_json)
  target_compile_definitions(test_run_realtime PRIVATE TABV_EXE="$<TARGET_FILE:tabv>")
  add_dependencies(test_run_realtime tabv tabv_components)
endif()

# Ctrl-C of `tabv run`: a hung constructor, a hung stop, a clean stop.
tabv_add_gtest(test_run_signals LABEL tools TIMEOUT 120
  SOURCES test_run_signals.cpp
  LIBS tabv::test_support)
target_compile_definitions(test_run_signals PRIVATE TABV_EXE="$<TARGET_FILE:tabv>")
add_dependencies(test_run_signals tabv tabv_components)

tabv_add_gtest(test_cli_live LABEL tools TIMEOUT 180
  SOURCES test_cli_live.cpp
  LIBS tabv::runtime tabv::test_support)
target_compile_definitions(test_cli_live PRIVATE TABV_EXE="$<TARGET_FILE:tabv>")
add_dependencies(test_cli_live tabv tabv_components)

# `tabv bag record | info | play` on a running graph; the recordings are checked with @mcap/core
# (tests/bag/read_mcap.js, installed by tools/setup.sh into build/npm; the checks that need it are
# skipped with a message when it is missing).
if(TARGET tabv_introspect_test_publisher)  # the introspection tools are built
  find_program(TABV_NODE_EXE node)
  if(NOT TABV_NODE_EXE)
    set(TABV_NODE_EXE "")
  endif()
  tabv_add_gtest(test_bag LABEL tools TIMEOUT 180
    SOURCES test_bag.cpp
    LIBS tabv::test_support nlohmann_json::nlohmann_json)
  target_compile_definitions(test_bag PRIVATE TABV_EXE="$<TARGET_FILE:tabv>" TABV_NODE_EXE="${TABV_NODE_EXE}"
    TABV_TEST_PUBLISHER="$<TARGET_FILE:tabv_introspect_test_publisher>")
  add_dependencies(test_bag tabv tabv_components tabv_introspect_test_publisher)
endif()

# TABV_DDS_INTERFACE against an application with Cyclone's default configuration.
add_executable(tabv_cyclone_default_publisher cyclone_default_publisher.cpp)
target_link_libraries(tabv_cyclone_default_publisher PRIVATE tabv::msgs CycloneDDS::ddsc tabv::warnings)
tabv_add_gtest(test_dds_interface LABEL tools TIMEOUT 180
  SOURCES test_dds_interface.cpp
  LIBS tabv::test_support)
target_compile_definitions(test_dds_interface PRIVATE TABV_EXE="$<TARGET_FILE:tabv>"
  PUBLISHER_EXE="$<TARGET_FILE:tabv_cyclone_default_publisher>")
add_dependencies(test_dds_interface tabv tabv_cyclone_default_publisher)

# Every config file loads through the one loader; a typo in each kind of file names file and line.
if(TARGET tabv_sim_component AND TARGET tabv_nmpc_component AND TARGET tabv_indi_component AND TARGET tabv_trajectory_player)
  tabv_add_gtest(test_config_files LABEL config
    SOURCES test_config_files.cpp
    LIBS tabv::runtime tabv::sim tabv::sim_world tabv::mission tabv::model tabv::baseline_bench tabv::test_support)
  add_dependencies(test_config_files tabv_components)
endif()

# Component READMEs' params tables against `tabv params`.
tabv_add_gtest(test_readme_params LABEL tools
  SOURCES test_readme_params.cpp
  LIBS tabv::runtime tabv::test_support)
target_compile_definitions(test_readme_params PRIVATE TABV_EXE="$<TARGET_FILE:tabv>")
add_dependencies(test_readme_params tabv tabv_components)

# The whole navigation graph on a short world (label navigation).
if(TARGET tabv::system_bench)
  tabv_add_gtest(test_navigation LABEL navigation TIMEOUT 600
    SOURCES test_navigation.cpp
    LIBS tabv::system_bench tabv::test_support)
  add_dependencies(test_navigation tabv_components)
endif()

# Faults in a split graph: the planner's or the mapping's process ended mid-mission and started again (issue 16).
if(TARGET tabv_planner_component AND TARGET tabv_mission_component)
  # RUN_SERIAL: each runs the whole graph as two processes; beside other tests (ctest -j2) the
  # simulator ran far ahead of the test that ends a process at a given place.
  tabv_add_gtest(test_faults LABEL navigation TIMEOUT 600 RUN_SERIAL
    SOURCES test_faults.cpp
    LIBS tabv::runtime tabv::msgs tabv::test_support)
  target_compile_definitions(test_faults PRIVATE TABV_EXE="$<TARGET_FILE:tabv>")
  add_dependencies(test_faults tabv tabv_components)
endif()

# The planning benchmark harness (tabv bench planning) on a few trials of a small forest (label bench).
if(TARGET tabv::system_bench AND TARGET tabv::planning_bench)
  tabv_add_gtest(test_bench_planning LABEL bench TIMEOUT 300
    SOURCES test_bench_planning.cpp
    LIBS tabv::planning_bench)
endif()

# Bad arguments to bench_control --case heading-goals and bench_planning --planner (label bench).
if(TARGET bench_control AND TARGET bench_planning)
  tabv_add_gtest(test_bench_cli LABEL bench TIMEOUT 120
    SOURCES test_bench_cli.cpp
    LIBS tabv::test_support)
  target_compile_definitions(test_bench_cli PRIVATE BENCH_CONTROL_EXE="$<TARGET_FILE:bench_control>"
                                                    BENCH_PLANNING_EXE="$<TARGET_FILE:bench_planning>")
  add_dependencies(test_bench_cli bench_control bench_planning)
endif()

# The run report in a real browser (headless chromium).
if(TARGET tabv::system_bench)
  tabv_add_gtest(test_report LABEL tools TIMEOUT 120
    SOURCES test_report.cpp
    LIBS tabv::system_bench tabv::test_support)
endif()
