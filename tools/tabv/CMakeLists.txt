# build/bin/tabv: the one command line tool.
add_executable(tabv main.cpp run.cpp realtime_report.cpp bench.cpp params.cpp)
target_link_libraries(tabv PRIVATE tabv::runtime CLI11::CLI11 nlohmann_json::nlohmann_json tabv::warnings)
if(TARGET tabv::introspect)
  target_link_libraries(tabv PRIVATE tabv::introspect)
  target_compile_definitions(tabv PRIVATE TABV_HAVE_INTROSPECT=1)
endif()
if(TARGET tabv::system_bench)
  target_sources(tabv PRIVATE world.cpp)
  target_link_libraries(tabv PRIVATE tabv::system_bench tabv::planning_bench tabv::sim_world)
  target_compile_definitions(tabv PRIVATE TABV_HAVE_SYSTEM_BENCH=1)
endif()
# `tabv run` loads component libraries from build/lib; make sure they are built with the tool.
add_dependencies(tabv tabv_components)
