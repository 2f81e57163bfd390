# The `tabv` command line (CLI11): run, topic/node introspection, bench; bench/: system-level harnesses.
if("introspect" IN_LIST TABV_PARTS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/introspect/CMakeLists.txt)
  add_subdirectory(introspect)
endif()
# The system-level harnesses need the navigation stack's parts.
if(TARGET tabv::mapping AND TARGET tabv::planner AND TARGET tabv::mission)
  add_subdirectory(bench)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tabv/CMakeLists.txt)
  add_subdirectory(tabv)
endif()
