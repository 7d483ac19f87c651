# Fuzz targets (label fuzz): see fuzz_scenario.cpp.
#
# This file has two roles:
#  - inside the main (g++) build, it registers the CTest test `fuzz_scenario`, which runs
#    run_fuzz.sh: that script configures THIS folder on its own with clang into
#    <build>/fuzz-build, builds the libFuzzer target and runs it for a bounded time;
#  - configured on its own (by run_fuzz.sh, with CXX=clang++), it is a tiny project that builds
#    only fuzz_scenario from the scenario loader's sources, with no Cyclone DDS.

if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  cmake_minimum_required(VERSION 3.16)
  project(swarmnet_fuzz LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "fuzz: libFuzzer needs clang; configure with CXX=clang++ (got ${CMAKE_CXX_COMPILER_ID})")
  endif()
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
  find_package(spdlog REQUIRED)
  find_package(yaml-cpp REQUIRED)

  get_filename_component(SWARMNET_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)
  set(sanitizers -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_executable(fuzz_scenario
    fuzz_scenario.cpp
    ${SWARMNET_ROOT}/common/src/scenario.cpp
    ${SWARMNET_ROOT}/common/src/geometry.cpp
    ${SWARMNET_ROOT}/common/src/logging.cpp)
  target_include_directories(fuzz_scenario PRIVATE ${SWARMNET_ROOT}/common/include)
  target_compile_options(fuzz_scenario PRIVATE -g -O1 ${sanitizers})
  target_link_options(fuzz_scenario PRIVATE ${sanitizers})
  target_link_libraries(fuzz_scenario PRIVATE Eigen3::Eigen spdlog::spdlog yaml-cpp)
  return()
endif()

# Inside the main build: one CTest test that builds (with clang) and runs the fuzzer.
add_test(NAME fuzz_scenario
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh ${PROJECT_BINARY_DIR}/fuzz-build)
set_tests_properties(fuzz_scenario PROPERTIES
  LABELS fuzz
  TIMEOUT 300
  # CPU-bound for a minute: keep it off the cores of the timing-sensitive realtime/fault tests.
  RUN_SERIAL TRUE)
