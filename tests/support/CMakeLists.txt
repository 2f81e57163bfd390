# Test-only helpers shared by the components' suites (a counting operator new, ...).
add_library(tabv_test_support STATIC src/allocation_counter.cpp)
add_library(tabv::test_support ALIAS tabv_test_support)
target_include_directories(tabv_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tabv_test_support PRIVATE tabv::warnings)
