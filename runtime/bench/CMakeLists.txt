# The runtime benchmark (a program, not a test): build/bin/bench_runtime.
tabv_add_component(tabv_bench_source SOURCES source.cpp)
tabv_add_component(tabv_bench_sink SOURCES sink.cpp)
target_include_directories(tabv_bench_sink PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_executable(bench_runtime bench_runtime.cpp)
target_link_libraries(bench_runtime PRIVATE tabv::runtime CLI11::CLI11 nlohmann_json::nlohmann_json tabv::warnings)
add_dependencies(bench_runtime tabv_bench_source tabv_bench_sink)
