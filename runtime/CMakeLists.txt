add_subdirectory(config)  # libtabv_config, below everything else

# libtabv_runtime: component API, DDS wrappers, executor, clock, params, graph loader.
add_library(tabv_runtime SHARED
  src/error.cpp
  src/dds.cpp
  src/qos.cpp
  src/names.cpp
  src/clock.cpp
  src/logger.cpp
  src/params.cpp
  src/component_runtime.cpp
  src/graph_file.cpp
  src/graph.cpp
  src/elf_exports.cpp
  src/status.cpp
  src/rate_stats.cpp
)
add_library(tabv::runtime ALIAS tabv_runtime)
target_include_directories(tabv_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tabv_runtime
  PUBLIC tabv::config tabv::msgs CycloneDDS::ddsc Threads::Threads
  PRIVATE tabv::warnings ${CMAKE_DL_LIBS})

if(TABV_BUILD_TESTS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test/CMakeLists.txt)
  add_subdirectory(test)
endif()
if(TABV_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
