# System-level benchmark harnesses (the whole graph, as the paper's experiments): navigation here;
# `tabv bench navigation` runs bench_navigation, `tabv run --json/--report` uses the same harness.
add_library(tabv_system_bench STATIC src/navigation.cpp src/navigation_report.cpp src/heading_goals.cpp)
add_library(tabv::system_bench ALIAS tabv_system_bench)
target_include_directories(tabv_system_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tabv_system_bench
  PUBLIC tabv::runtime tabv::sim_world nlohmann_json::nlohmann_json Eigen3::Eigen
  PRIVATE tabv::msgs tabv::model tabv::model_msgs tabv::sim tabv::mapping tabv::mission tabv::warnings)
target_compile_definitions(tabv_system_bench PRIVATE
  TABV_SOURCE_DIR="${PROJECT_SOURCE_DIR}" TABV_COMPONENT_DIR="${PROJECT_BINARY_DIR}/lib")

add_executable(bench_navigation src/bench_navigation_main.cpp)
target_link_libraries(bench_navigation PRIVATE tabv::system_bench CLI11::CLI11 tabv::warnings)
add_dependencies(bench_navigation tabv_components)

# The paper's planning benchmark (Sec. VI-C, Fig. 8): `tabv bench planning` runs bench_planning.
add_library(tabv_planning_bench STATIC src/planning.cpp)
add_library(tabv::planning_bench ALIAS tabv_planning_bench)
target_include_directories(tabv_planning_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tabv_planning_bench
  PUBLIC tabv::planner tabv::sim_world tabv::model nlohmann_json::nlohmann_json Eigen3::Eigen
  PRIVATE tabv::baseline_planner tabv::mapping tabv::warnings)
target_compile_definitions(tabv_planning_bench PRIVATE TABV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bench_planning src/bench_planning_main.cpp)
target_link_libraries(bench_planning PRIVATE tabv::planning_bench CLI11::CLI11 tabv::warnings)
