include(Catch)

add_library(swarmnet_catch_main STATIC unit/catch_main.cpp)
target_link_libraries(swarmnet_catch_main PUBLIC Catch2::Catch2)

# Each discovered test runs its binary with its name as the filter. --warn NoTests makes a filter that
# matches nothing a failure, not a pass with no assertion: a name with ';' in it (CMake's list
# separator) was split in two, and 17 test cases ran under no ctest name until 2026-12-23.
function(swarmnet_unit_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE swarmnet_catch_main)
  catch_discover_tests(${name} EXTRA_ARGS --warn NoTests PROPERTIES LABELS unit)
endfunction()

swarmnet_unit_test(unit_common unit/test_geometry.cpp unit/test_scenario.cpp unit/test_interest.cpp unit/test_wire_checks.cpp unit/test_topics.cpp unit/test_event_kinds.cpp
  unit/test_output.cpp unit/test_cli.cpp)
# swarmnet_dds for convert.hpp: the behaviour parameters' YAML -> mission message -> scenario round trip.
target_link_libraries(unit_common PRIVATE swarmnet_core swarmnet_dds Boost::program_options) # program_options: test_cli.cpp
target_compile_definitions(unit_common PRIVATE SWARMNET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(unit_common PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support) # read_text.hpp

swarmnet_unit_test(unit_planner unit/test_planner.cpp)
target_link_libraries(unit_planner PRIVATE swarmnet_planner_core nlohmann_json::nlohmann_json)
target_compile_definitions(unit_planner PRIVATE SWARMNET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

swarmnet_unit_test(unit_behaviors unit/test_behaviors.cpp)
target_link_libraries(unit_behaviors PRIVATE swarmnet_agent_core)

swarmnet_unit_test(unit_world unit/test_dynamics.cpp unit/test_metrics.cpp unit/test_report.cpp unit/test_slot_authority.cpp unit/test_threat_picture.cpp unit/test_swarm_picture.cpp unit/test_radio.cpp unit/test_command_timing.cpp unit/test_run.cpp unit/test_command_book.cpp unit/test_fault_book.cpp unit/test_roster.cpp)
target_link_libraries(unit_world PRIVATE swarmnet_world_core nlohmann_json::nlohmann_json)
target_include_directories(unit_world PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support) # far_apart.hpp

add_subdirectory(integration)
add_subdirectory(fuzz)
add_subdirectory(docker)
add_subdirectory(hosts)

swarmnet_unit_test(unit_tools unit/test_scenario_gen.cpp unit/test_campaign.cpp)
target_link_libraries(unit_tools PRIVATE swarmnet_scenario_gen swarmnet_planner_core swarmnet_offline swarmnet_campaign nlohmann_json::nlohmann_json)
target_compile_definitions(unit_tools PRIVATE SWARMNET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(unit_tools PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support) # read_text.hpp

# The parameter tables through the scenario writer (tools), the parser and the mission message (dds).
swarmnet_unit_test(unit_params unit/test_params.cpp)
target_link_libraries(unit_params PRIVATE swarmnet_scenario_gen swarmnet_core swarmnet_dds)
target_compile_definitions(unit_params PRIVATE SWARMNET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(unit_params PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support) # read_text.hpp

# The agent's core beyond the behaviours: the lock-step tick barrier (no DDS).
swarmnet_unit_test(unit_agent unit/test_tick_barrier.cpp unit/test_id_list.cpp unit/test_heard_table.cpp
                   unit/test_pilot.cpp)
target_link_libraries(unit_agent PRIVATE swarmnet_agent_core)
target_compile_definitions(unit_agent PRIVATE SWARMNET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The safety filter against the world's own integrator and hazard check, and in flight (issue 24).
swarmnet_unit_test(unit_safety unit/test_safety_filter.cpp unit/test_safe_flight.cpp)
target_link_libraries(unit_safety PRIVATE swarmnet_agent_core swarmnet_world_core swarmnet_offline)

# swarm-view's core and web server (loopback sockets, no DDS).
swarmnet_unit_test(unit_view unit/test_view.cpp)
target_link_libraries(unit_view PRIVATE swarmnet_view_app)
target_include_directories(unit_view PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support) # loopback_client.hpp, shared with integration_view
