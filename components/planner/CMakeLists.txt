# tabv::planner — kinodynamic terrestrial-aerial search and MINCO refinement (paper Sec. IV), a plain
# library without DDS.
find_package(Ceres 2.1 REQUIRED)

add_library(tabv_planner STATIC
  src/planner_params.cpp
  src/distance_field.cpp
  src/minco.cpp
  src/minco_refiner.cpp
  src/kinodynamic_search.cpp
  src/verify.cpp
  src/planner.cpp
  src/scenarios.cpp
  src/replanner.cpp
  src/braking.cpp
)
add_library(tabv::planner ALIAS tabv_planner)
target_include_directories(tabv_planner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tabv_planner PUBLIC tabv::model Eigen3::Eigen PRIVATE Ceres::ceres tabv::warnings)

tabv_add_gtest(test_planner LABEL planner
  SOURCES
    test/minco_test.cpp
    test/cost_gradient_test.cpp
    test/distance_field_test.cpp
    test/scenario_test.cpp
    test/bad_input_test.cpp
    test/search_test.cpp
    test/verify_test.cpp
    test/refiner_test.cpp
    test/random_world_test.cpp
    test/replanner_test.cpp
    test/braking_test.cpp
  LIBS tabv::planner)

tabv_add_benchmark(bench_planner_core SOURCES bench/bench_planner_core.cpp LIBS tabv::planner)

# Planning on the sensed map (map_planning.hpp): the window's ESDF from the occupancy map and the
# plan with the unseen-side margin and its fallback. Needs the mapping part.
if(TARGET tabv::mapping)
  add_library(tabv_planner_map STATIC src/map_planning.cpp)
  add_library(tabv::planner_map ALIAS tabv_planner_map)
  target_link_libraries(tabv_planner_map PUBLIC tabv::planner tabv::mapping PRIVATE tabv::warnings)
  tabv_add_gtest(test_planner_map LABEL planner
    SOURCES test/map_planning_test.cpp
    LIBS tabv::planner_map)
endif()

# The DDS component (the only file with runtime/DDS code): build/lib/libtabv_planner_component.so.
# It plans on the mapping component's occupancy through a mapping ESDF (esdf_field.hpp). With
# planner: previous it runs the baseline of components/baseline (tabv::baseline_planner, defined
# there, after this folder), so it needs that part too.
if(TARGET tabv::mapping AND "baseline" IN_LIST TABV_PARTS)
  tabv_add_component(tabv_planner_component SOURCES component.cpp
    LIBS tabv::planner tabv::planner_map tabv::baseline_planner tabv::mapping tabv::model tabv::model_msgs)
  # Bad input on each input of the component, from a DDS participant of the test (issue 16).
  tabv_add_gtest(test_planner_bad_input LABEL planner SOURCES test/planner_bad_input_test.cpp
    LIBS tabv::model tabv::runtime tabv::msgs tabv::test_support)
  if(TARGET test_planner_bad_input)
    target_include_directories(test_planner_bad_input PRIVATE ${PROJECT_SOURCE_DIR}/tests)
    add_dependencies(test_planner_bad_input tabv_components)
  endif()
endif()
