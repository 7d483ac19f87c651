# Integration tests: the real processes, launched by scripts/run_swarm.sh, asserted from their outputs.
add_library(swarmnet_harness STATIC harness.cpp)
target_include_directories(swarmnet_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swarmnet_harness PUBLIC swarmnet_core nlohmann_json::nlohmann_json Catch2::Catch2 PRIVATE yaml-cpp)
target_compile_definitions(swarmnet_harness PUBLIC
  SWARMNET_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SWARMNET_BUILD_DIR="${PROJECT_BINARY_DIR}")

add_executable(integration_mission test_mission.cpp)
target_link_libraries(integration_mission PRIVATE swarmnet_harness swarmnet_catch_main)
add_dependencies(integration_mission swarm-world swarm-planner swarm-agent)
catch_discover_tests(integration_mission PROPERTIES LABELS integration TIMEOUT 300)
