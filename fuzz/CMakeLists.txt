# libFuzzer targets of the file parsers (only with -DTABV_FUZZ=ON, clang; see README.md here and
# tools/fuzz.sh). The whole build dir is compiled with ASan + UBSan + coverage (top-level
# CMakeLists.txt); these executables add libFuzzer's main.

# tabv_add_fuzzer(<name> LIBS <lib...>): bin/<name> from <name>.cpp, seeds in corpus/<name>/.
set(TABV_FUZZERS "")
function(tabv_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} tabv::warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set(TABV_FUZZERS ${TABV_FUZZERS} ${name} PARENT_SCOPE)
  # Opt-in smoke (ctest --test-dir build-fuzz -L fuzz): 20 s from the seeds, new inputs into the
  # build dir (the first corpus dir is the one libFuzzer writes to), never into the repository.
  set(work ${CMAKE_CURRENT_BINARY_DIR}/smoke/${name})
  add_test(NAME ${name}_smoke
    COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1
      $<TARGET_FILE:${name}> -max_total_time=20 -timeout=10 -rss_limit_mb=2048
      ${work}/corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
    WORKING_DIRECTORY ${work})
  set_tests_properties(${name}_smoke PROPERTIES LABELS fuzz TIMEOUT 120)
  file(MAKE_DIRECTORY ${work}/corpus)
  # The plain file a graph's params_file may name (fuzz_graph skips names with a '/').
  file(COPY ${CMAKE_CURRENT_SOURCE_DIR}/params.yaml DESTINATION ${work})
endfunction()

tabv_add_fuzzer(fuzz_graph LIBS tabv::runtime)
tabv_add_fuzzer(fuzz_params LIBS tabv::runtime tabv::model tabv::sim)
tabv_add_fuzzer(fuzz_world LIBS tabv::sim_world)
tabv_add_fuzzer(fuzz_goals LIBS tabv::mission)
tabv_add_fuzzer(fuzz_trajectory LIBS tabv::mission tabv::model)

# fuzz_params reads the component libraries of build/lib: they come with it.
add_dependencies(fuzz_params tabv_components)
add_custom_target(tabv_fuzzers DEPENDS ${TABV_FUZZERS})
