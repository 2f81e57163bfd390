cmake_minimum_required(VERSION 3.22)
project(tabv VERSION 0.1.0 LANGUAGES C CXX)  # C: idlc generates C99 sources

# ---- global settings (targets-only below this block) -------------------------------------------
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# Executables in build/bin, component libraries (dlopen'ed MODULEs and shared libs) in build/lib.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_BUILD_RPATH ${PROJECT_BINARY_DIR}/lib)

option(TABV_BUILD_TESTS "Build the gtest suites" ON)
option(TABV_BUILD_BENCHMARKS "Build the benchmark programs" ON)
# libFuzzer targets of the file parsers (fuzz/, run by tools/fuzz.sh). Clang only: every library of
# the build gets ASan + UBSan + coverage instrumentation, so use a build directory of its own.
option(TABV_FUZZ "Build the libFuzzer targets (clang; instruments the whole build dir)" OFF)
if(TABV_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang" OR NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "TABV_FUZZ=ON needs clang (libFuzzer): configure with "
                        "-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ (tools/fuzz.sh does)")
  endif()
  # One set of flags for every target of this build dir (the libraries under the fuzzers must be
  # instrumented too); the fuzz targets add -fsanitize=fuzzer at link time (fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=address,undefined,fuzzer-no-link -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined)
endif()

# Sanitizers over a whole build dir of their own (tools/sanitize.sh): address = ASan + UBSan,
# thread = TSan. Every library and executable of the dir is instrumented; the components loaded
# with dlopen too.
set(TABV_SANITIZE "" CACHE STRING "Instrument the build dir: address (ASan + UBSan) or thread (TSan)")
if(TABV_SANITIZE STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined)
elseif(TABV_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
elseif(NOT TABV_SANITIZE STREQUAL "")
  message(FATAL_ERROR "TABV_SANITIZE='${TABV_SANITIZE}': must be empty, 'address' or 'thread'")
endif()
if(TABV_SANITIZE AND TABV_FUZZ)
  message(FATAL_ERROR "TABV_SANITIZE and TABV_FUZZ: use one per build dir (the fuzz build has ASan + UBSan)")
endif()

include(CTest)
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(TabvHelpers)

# ---- dependencies (Debian 12 packages; tools/setup.sh installs them) ----------------------------
find_package(CycloneDDS REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(mujoco 2.2 REQUIRED)
# Mapping: PCL (only the parts used; the full set drags in VTK), OctoMap, dynamicEDT3D (benchmark).
find_package(PCL 1.12 REQUIRED COMPONENTS common filters)
find_package(octomap REQUIRED)
find_package(dynamicEDT3D REQUIRED)
if(TABV_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(TABV_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# ---- warnings through one INTERFACE target ------------------------------------------------------
add_library(tabv_warnings INTERFACE)
add_library(tabv::warnings ALIAS tabv_warnings)
target_compile_options(tabv_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
                            -Wcast-align -Woverloaded-virtual -Wnull-dereference>)

# ---- the parts ----------------------------------------------------------------------------------
add_custom_target(tabv_components)  # every component module; tests of the graph depend on it
add_subdirectory(idl)
add_subdirectory(runtime)
if(TABV_BUILD_TESTS)
  add_subdirectory(tests/support)  # test helpers the components' suites share
endif()
# Components are added when their folder has a CMakeLists.txt, in dependency order.
# TABV_PARTS restricts the build to some of them (for working on one part alone).
set(TABV_ALL_COMPONENTS model examples sim mapping planner nmpc indi baseline mission)
set(TABV_PARTS "${TABV_ALL_COMPONENTS};introspect" CACHE STRING "Components (and 'introspect') to build")
foreach(component ${TABV_ALL_COMPONENTS})
  if(component IN_LIST TABV_PARTS AND EXISTS ${PROJECT_SOURCE_DIR}/components/${component}/CMakeLists.txt)
    add_subdirectory(components/${component})
  endif()
endforeach()
add_subdirectory(tools)
if(TABV_BUILD_TESTS AND EXISTS ${PROJECT_SOURCE_DIR}/tests/CMakeLists.txt)
  add_subdirectory(tests)
endif()
if(TABV_FUZZ)
  add_subdirectory(fuzz)
endif()
