# Core: kinematics, hazard detection, the slot authority, swarm metrics and the run report (no DDS).
add_library(swarmnet_world_core STATIC
  src/command_book.cpp
  src/command_timing.cpp
  src/fault_book.cpp
  src/dynamics.cpp
  src/hazards.cpp
  src/radio.cpp
  src/roster.cpp
  src/run.cpp
  src/safety_tally.cpp
  src/sim_world.cpp
  src/slot_authority.cpp
  src/threat_picture.cpp
  src/metrics.cpp
  src/report/json.cpp
  src/report/json_read.cpp
  src/report/csv.cpp
  src/report/svg.cpp
  src/report/layers.cpp
  src/report/figures.cpp
  src/report/html.cpp
  src/report/outputs.cpp)
target_include_directories(swarmnet_world_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src) # src/report/*.hpp: the report writers' private headers
target_link_libraries(swarmnet_world_core PUBLIC swarmnet_core swarmnet_agent_core nlohmann_json::nlohmann_json) # nlohmann: report_json.hpp

# Glue: scenario in, mission out; commands in, states, hits and status out.
add_library(swarmnet_world_app STATIC src/world_app.cpp src/world_samples.cpp src/world_out.cpp)
target_include_directories(swarmnet_world_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarmnet_world_app PUBLIC swarmnet_world_core swarmnet_dds PRIVATE nlohmann_json::nlohmann_json)

add_executable(swarm-world src/main.cpp)
target_link_libraries(swarm-world PRIVATE swarmnet_world_app Boost::program_options)

# swarm-fault: injects a fault at a given simulated time and tells the world (FaultEvent).
add_executable(swarm-fault src/fault_main.cpp)
target_link_libraries(swarm-fault PRIVATE swarmnet_dds Boost::program_options)
