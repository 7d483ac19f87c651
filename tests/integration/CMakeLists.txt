# Integration tests: the real processes, launched by scripts/run_swarm.sh, asserted from their outputs.
# Label "sanitize": the ones scripts/test.sh runs again in the ASan+UBSan build tree.

# catch_discover_tests(PROPERTIES LABELS "a;b") loses the list: set the labels and timeout on the
# discovered tests afterwards, from a file CTest includes once discovery has run. Exit code 77 is
# "skipped" (harness.hpp skipTest: a tool the test needs is missing here).
# swarmnet_integration_tests(TARGET LABELS TIMEOUT [SERIAL]): SERIAL: every test of TARGET runs alone.
function(swarmnet_integration_tests target labels timeout)
  catch_discover_tests(${target} TEST_LIST ${target}_TESTS EXTRA_ARGS --warn NoTests) # tests/CMakeLists.txt says why
  set(props "${CMAKE_CURRENT_BINARY_DIR}/${target}_props.cmake")
  set(serial "")
  if("SERIAL" IN_LIST ARGN)
    set(serial " RUN_SERIAL TRUE")
  endif()
  file(WRITE "${props}"
    "foreach(t IN LISTS ${target}_TESTS)\n  set_tests_properties(\"\${t}\" PROPERTIES LABELS \"${labels}\" TIMEOUT ${timeout} SKIP_RETURN_CODE 77${serial})\nendforeach()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${props}")
endfunction()
add_library(swarmnet_harness STATIC harness.cpp)
target_include_directories(swarmnet_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swarmnet_harness PUBLIC swarmnet_core nlohmann_json::nlohmann_json Catch2::Catch2 PRIVATE yaml-cpp)
target_compile_definitions(swarmnet_harness PUBLIC
  SWARMNET_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SWARMNET_BUILD_DIR="${PROJECT_BINARY_DIR}")

add_executable(integration_mission test_mission.cpp)
target_link_libraries(integration_mission PRIVATE swarmnet_harness swarmnet_catch_main)
add_dependencies(integration_mission swarm-world swarm-planner swarm-agent swarm-sim swarm-scenario)
swarmnet_integration_tests(integration_mission "integration;sanitize" 300)
# The 100-process test loads both cores by design: it runs alone, so that a timing-sensitive test
# beside it (a lock-step layout's agents hold 1 s leases) is not starved into losing a UAV.
set(serial "${CMAKE_CURRENT_BINARY_DIR}/integration_mission_serial.cmake")
file(WRITE "${serial}" "set_tests_properties(\"100 UAV processes on this machine: no wedge, the run ends with the world's report\" PROPERTIES RUN_SERIAL TRUE)\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${serial}")

# Bad input: malformed scenarios and options, through the real binaries and the launcher.
add_executable(integration_bad_input test_bad_input.cpp)
target_link_libraries(integration_bad_input PRIVATE swarmnet_harness swarmnet_catch_main)
add_dependencies(integration_bad_input swarm-world swarm-planner swarm-agent swarm-fault)
swarmnet_integration_tests(integration_bad_input "integration;fault;sanitize" 300)

# Bad samples on the wire, from the test's own rogue DDS writers, during a real mission.
add_executable(integration_rogue test_rogue.cpp)
target_link_libraries(integration_rogue PRIVATE swarmnet_harness swarmnet_catch_main swarmnet_dds)
add_dependencies(integration_rogue swarm-world swarm-planner swarm-agent)
swarmnet_integration_tests(integration_rogue "integration;fault;sanitize" 300)

# The DDS layer's threading: listeners that run the app's code under the app's lock.
add_executable(integration_dds test_dds_layer.cpp)
target_link_libraries(integration_dds PRIVATE swarmnet_harness swarmnet_catch_main swarmnet_dds)
swarmnet_integration_tests(integration_dds "integration;sanitize" 120)

# Scripted faults: kill, restart, planner and world loss, lossy network.
add_executable(integration_faults test_faults.cpp)
target_link_libraries(integration_faults PRIVATE swarmnet_harness swarmnet_catch_main swarmnet_dds)
add_dependencies(integration_faults swarm-world swarm-planner swarm-agent swarm-fault)
swarmnet_integration_tests(integration_faults "integration;fault;sanitize" 600)

# The start-up storm: 100 agent processes, 20 of them killed and restarted during the slot claims
# (run_swarm.sh --storm). Both cores by design: it runs alone (as the 100-process mission test).
add_executable(integration_storm test_storm.cpp)
target_link_libraries(integration_storm PRIVATE swarmnet_harness swarmnet_catch_main)
add_dependencies(integration_storm swarm-world swarm-planner swarm-agent swarm-fault swarm-scenario)
swarmnet_integration_tests(integration_storm "integration;fault" 600 SERIAL)

# scripts/campaign.sh: generated scenarios (swarm-scenario) flown one by one, collected by swarm-campaign.
add_executable(integration_campaign test_campaign.cpp)
target_link_libraries(integration_campaign PRIVATE swarmnet_harness swarmnet_catch_main)
add_dependencies(integration_campaign swarm-world swarm-planner swarm-agent swarm-fault swarm-scenario swarm-campaign)
swarmnet_integration_tests(integration_campaign "integration;sanitize" 900)

# DDS Security (scripts/make_security.sh, run_swarm.sh --secure): what a participant without
# credentials, or with another role's, can and cannot do; the wire (tcpdump, when root).
add_executable(integration_security test_security.cpp)
target_link_libraries(integration_security PRIVATE swarmnet_harness swarmnet_catch_main swarmnet_dds)
add_dependencies(integration_security swarm-world swarm-planner swarm-agent swarm-fault)
swarmnet_integration_tests(integration_security "integration;security" 300)

# swarm-view in headless Chromium (tests skip without it): the live page, the replay, bad clients.
add_executable(integration_view test_view.cpp browser.cpp)
target_link_libraries(integration_view PRIVATE swarmnet_harness swarmnet_catch_main)
target_include_directories(integration_view PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
add_dependencies(integration_view swarm-world swarm-planner swarm-agent swarm-view)
swarmnet_integration_tests(integration_view "integration;view" 300)

# A second DDS vendor reads the swarm: Fast DDS (tools/interop) decodes a realtime run's mission,
# route, states and status (docs/interop.md); and Cyclone's side: every topic written as XCDR1.
# Without Fast DDS the reader is not built: its test cases warn that they skipped, and a stand-in
# test reports itself skipped to CTest.
add_executable(integration_interop test_interop.cpp)
target_link_libraries(integration_interop PRIVATE swarmnet_harness swarmnet_catch_main swarmnet_dds)
add_dependencies(integration_interop swarm-world swarm-planner swarm-agent)
swarmnet_integration_tests(integration_interop "integration;interop" 420)
if(TARGET swarm-interop-fastdds)
  add_dependencies(integration_interop swarm-interop-fastdds)
else()
  add_test(NAME integration_interop_fastdds_absent COMMAND sh -c
    "echo 'SKIPPED: the Fast DDS interop tests need libfastrtps-dev, libfastcdr-dev and fastddsgen (scripts/setup.sh), then a new cmake run'; exit 77")
  set_tests_properties(integration_interop_fastdds_absent PROPERTIES LABELS "integration;interop" SKIP_RETURN_CODE 77)
endif()
