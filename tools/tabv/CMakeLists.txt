add_executable(tabv main.cpp)
target_link_libraries(tabv PRIVATE tabv::runtime CLI11::CLI11 tabv::warnings)
