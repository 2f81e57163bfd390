# libtabv_config: the one strict YAML loader for every config file and params struct (yaml-cpp and
# Eigen, nothing of DDS, so that the model library can use it as well as the runtime).
add_library(tabv_config SHARED src/config.cpp)
add_library(tabv::config ALIAS tabv_config)
target_include_directories(tabv_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tabv_config PUBLIC yaml-cpp Eigen3::Eigen PRIVATE tabv::warnings)

tabv_add_gtest(config_test LABEL config SOURCES test/config_test.cpp LIBS tabv::config)
