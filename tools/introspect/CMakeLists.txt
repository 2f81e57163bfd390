# tabv::introspect: the `tabv topic …`, `tabv node …`, `tabv param …`, `tabv interface show` and `tabv bag …` commands (DDS introspection with XTypes
# type discovery, no generated code), the generic sample printer and JSON they use, and MCAP files.

# tabv::bag_files: MCAP files and their conversion to Foxglove's well-known schemas, without DDS
# (`tabv bag info | foxglove` are thin adapters over it; the tests use it directly).
add_library(tabv_bag_files STATIC src/mcap.cpp src/foxglove.cpp)
add_library(tabv::bag_files ALIAS tabv_bag_files)
target_include_directories(tabv_bag_files PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tabv_bag_files PUBLIC tabv::config PRIVATE nlohmann_json::nlohmann_json tabv::warnings)

add_library(tabv_introspect STATIC
  src/bag_commands.cpp
  src/commands.cpp
  src/discovery.cpp
  src/dynamic_topic.cpp
  src/param_commands.cpp
  src/rate_stats.cpp
  src/sample_json.cpp
  src/sample_printer.cpp
  src/sim_clock.cpp
  src/topic_commands.cpp
  src/topic_pub.cpp
)
add_library(tabv::introspect ALIAS tabv_introspect)
target_include_directories(tabv_introspect PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tabv_introspect
  PUBLIC tabv::bag_files CLI11::CLI11 CycloneDDS::ddsc nlohmann_json::nlohmann_json
  PRIVATE tabv::runtime tabv::warnings ${CMAKE_DL_LIBS})

if(TABV_BUILD_TESTS)
  add_subdirectory(test)
endif()
