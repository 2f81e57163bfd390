# The `tabv` command line (CLI11): run, topic/node introspection, bench.
if("introspect" IN_LIST TABV_PARTS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/introspect/CMakeLists.txt)
  add_subdirectory(introspect)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tabv/CMakeLists.txt)
  add_subdirectory(tabv)
endif()
