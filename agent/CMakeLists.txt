# Core: the paper's behaviours summed into one steering acceleration, the lock-step tick barrier
# (when a tick's command may be computed), the heard table, and the pilot (one UAV's protocol:
# slot, mission, routes and pictures, the world gone and back, resends) and the crew (the rules
# that span the K UAVs of a process) (no DDS).
add_library(swarmnet_agent_core STATIC
  src/behaviors.cpp
  src/crew.cpp
  src/heard_table.cpp
  src/id_list.cpp
  src/pilot.cpp
  src/safety_filter.cpp
  src/steering.cpp
  src/tick_barrier.cpp)
target_include_directories(swarmnet_agent_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarmnet_agent_core PUBLIC swarmnet_core)

# Glue: mission, route, states in; state and steering command out.
add_library(swarmnet_agent_app STATIC src/agent_app.cpp src/pilot_wire.cpp)
target_include_directories(swarmnet_agent_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarmnet_agent_app PUBLIC swarmnet_agent_core swarmnet_dds)

add_executable(swarm-agent src/main.cpp)
target_link_libraries(swarm-agent PRIVATE swarmnet_agent_app Boost::program_options)
