# Helpers shared by every part of the build. Keep them small: they only remove repetition.

# tabv_add_gtest(<target> LABEL <part> SOURCES <src...> [LIBS <lib...>] [TIMEOUT <s>] [RUN_SERIAL])
# A gtest executable (in build/tests) whose tests are discovered into ctest, each labelled <part>;
# RUN_SERIAL: ctest runs none of them beside another test.
function(tabv_add_gtest target)
  cmake_parse_arguments(ARG "RUN_SERIAL" "LABEL;TIMEOUT" "SOURCES;LIBS" ${ARGN})
  if(NOT TABV_BUILD_TESTS)
    return()
  endif()
  if(NOT ARG_LABEL)
    message(FATAL_ERROR "tabv_add_gtest(${target}): LABEL is required")
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  add_executable(${target} ${ARG_SOURCES})
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  target_link_libraries(${target} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main tabv::warnings)
  target_compile_definitions(${target} PRIVATE
    TABV_SOURCE_DIR="${PROJECT_SOURCE_DIR}" TABV_BINARY_DIR="${PROJECT_BINARY_DIR}")
  set(serial "")
  if(ARG_RUN_SERIAL)
    set(serial RUN_SERIAL TRUE)
  endif()
  gtest_discover_tests(${target}
    DISCOVERY_MODE PRE_TEST
    PROPERTIES LABELS ${ARG_LABEL} TIMEOUT ${ARG_TIMEOUT} ${serial})
endfunction()

# tabv_add_component(<target> SOURCES component.cpp LIBS <core libs...>)
# A dlopen'ed component MODULE (build/lib/lib<target>.so) with the runtime linked in.
function(tabv_add_component target)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_library(${target} MODULE ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE tabv::runtime tabv::msgs ${ARG_LIBS} tabv::warnings)
  set_target_properties(${target} PROPERTIES CXX_VISIBILITY_PRESET hidden)
  add_dependencies(tabv_components ${target})
endfunction()

# tabv_add_benchmark(<target> SOURCES <src...> [LIBS <lib...>])
function(tabv_add_benchmark target)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  if(NOT TABV_BUILD_BENCHMARKS)
    return()
  endif()
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE ${ARG_LIBS} benchmark::benchmark tabv::warnings)
endfunction()
