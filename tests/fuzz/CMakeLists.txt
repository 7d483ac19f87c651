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
  # fuzz_target(NAME FUZZ_SOURCE SOURCES common/src files... [WORLD_SOURCES simworld/src files...]
  # [LIBS libs...]): a libFuzzer target built from the project's own sources, with every sanitizer on.
  function(fuzz_target name main)
    cmake_parse_arguments(F "" "" "SOURCES;WORLD_SOURCES;LIBS" ${ARGN})
    list(TRANSFORM F_SOURCES PREPEND ${SWARMNET_ROOT}/common/src/)
    list(TRANSFORM F_WORLD_SOURCES PREPEND ${SWARMNET_ROOT}/simworld/src/)
    add_executable(${name} ${main} ${F_SOURCES} ${F_WORLD_SOURCES})
    target_include_directories(${name} PRIVATE ${SWARMNET_ROOT}/common/include ${SWARMNET_ROOT}/simworld/include)
    target_compile_options(${name} PRIVATE -g -O1 ${sanitizers})
    target_link_options(${name} PRIVATE ${sanitizers})
    target_link_libraries(${name} PRIVATE ${F_LIBS} Eigen3::Eigen spdlog::spdlog yaml-cpp)
  endfunction()

  fuzz_target(fuzz_scenario fuzz_scenario.cpp SOURCES scenario.cpp scenario_check.cpp params.cpp plain_threats.cpp geometry.cpp logging.cpp)

  # fuzz_wire: the checks on received samples (common/src/convert.cpp), on the generated C types of
  # idl/ (idlc, as in the main build; the generated .c compiled as C, once).
  enable_language(C)
  find_package(CycloneDDS REQUIRED)
  file(GLOB idl_files ${SWARMNET_ROOT}/idl/*.idl)
  idlc_generate(TARGET fuzz_idl_gen FILES ${idl_files} INCLUDES ${SWARMNET_ROOT}/idl)
  add_library(fuzz_msgs STATIC)
  target_link_libraries(fuzz_msgs PRIVATE fuzz_idl_gen)
  target_include_directories(fuzz_msgs PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
  target_link_libraries(fuzz_msgs PUBLIC CycloneDDS::ddsc)
  fuzz_target(fuzz_wire fuzz_wire.cpp SOURCES convert.cpp scenario.cpp scenario_check.cpp params.cpp plain_threats.cpp swarm_picture.cpp geometry.cpp logging.cpp
              LIBS fuzz_msgs)
  # fuzz_slots: the slot protocol's core (world::SlotAuthority on a SimWorld), as the world's glue drives it.
  fuzz_target(fuzz_slots fuzz_slots.cpp SOURCES convert.cpp scenario.cpp scenario_check.cpp params.cpp plain_threats.cpp swarm_picture.cpp geometry.cpp logging.cpp
              WORLD_SOURCES slot_authority.cpp sim_world.cpp safety_tally.cpp dynamics.cpp hazards.cpp metrics.cpp threat_picture.cpp
              LIBS fuzz_msgs)
  return()
endif()

# Inside the main build: one CTest test per target, each building (with clang) and running it.
add_test(NAME fuzz_scenario
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh ${PROJECT_BINARY_DIR}/fuzz-build fuzz_scenario)
add_test(NAME fuzz_wire
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh ${PROJECT_BINARY_DIR}/fuzz-build fuzz_wire)
add_test(NAME fuzz_slots
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh ${PROJECT_BINARY_DIR}/fuzz-build fuzz_slots)
set_tests_properties(fuzz_scenario fuzz_wire fuzz_slots PROPERTIES
  LABELS fuzz
  TIMEOUT 300
  # CPU-bound for a minute: keep it off the cores of the timing-sensitive realtime/fault tests
  # (and off each other's build folder).
  RUN_SERIAL TRUE)
