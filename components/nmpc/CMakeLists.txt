# NMPC tracking controller core (paper Sec. V-A): dense QP, real-time iteration, benchmark.
add_library(tabv_nmpc_qp STATIC src/dense_qp.cpp)
add_library(tabv::nmpc_qp ALIAS tabv_nmpc_qp)
target_include_directories(tabv_nmpc_qp PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tabv_nmpc_qp PUBLIC Eigen3::Eigen PRIVATE tabv::warnings)

tabv_add_gtest(test_nmpc_qp LABEL nmpc SOURCES test/test_dense_qp.cpp LIBS tabv::nmpc_qp)
