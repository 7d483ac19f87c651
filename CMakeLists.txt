cmake_minimum_required(VERSION 3.16)
project(swarmnet VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)


find_package(CycloneDDS 0.10 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# The tests need Catch2 (scripts/setup.sh --tests); without it the system builds and flies, untested.
find_package(Catch2 2 QUIET)
find_package(Threads REQUIRED)

add_compile_options(-Wall -Wextra)

# Sanitizer builds (issue 17): -DSWARMNET_SANITIZE=address,undefined or =thread, in a build tree of
# their own. Every target, C and C++, is compiled and linked with them; a finding stops the process
# (no recovery), so a test that trips one fails.
set(SWARMNET_SANITIZE "" CACHE STRING "sanitizers for every target: address,undefined | thread | empty")
if(SWARMNET_SANITIZE)
  if(NOT SWARMNET_SANITIZE MATCHES "^(address,undefined|undefined,address|address|undefined|thread)$")
    message(FATAL_ERROR "SWARMNET_SANITIZE: '${SWARMNET_SANITIZE}' is not one of address,undefined | address | undefined | thread")
  endif()
  add_compile_options(-fsanitize=${SWARMNET_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${SWARMNET_SANITIZE})
endif()

enable_testing()
include(CTest)

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(planner)
add_subdirectory(agent)
add_subdirectory(simworld)
add_subdirectory(view)
add_subdirectory(tools)
if(Catch2_FOUND)
  add_subdirectory(tests)
else()
  message(STATUS "tests: not built (no Catch2 v2: scripts/setup.sh --tests installs it, then a new cmake run)")
endif()
