# Core: cost, graph, search, route I/O, k sweep (no DDS), unit-tested in tests/unit/test_planner.cpp.
add_library(swarmnet_planner_core STATIC
  src/config.cpp
  src/cost.cpp
  src/graph.cpp
  src/search.cpp
  src/sweep.cpp
  src/route_io.cpp
  src/route_planner.cpp)
target_include_directories(swarmnet_planner_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  # '#pragma omp simd' on the cut-off sums (cost.cpp), no OpenMP runtime.
  target_compile_options(swarmnet_planner_core PRIVATE -fopenmp-simd)
endif()
target_link_libraries(swarmnet_planner_core PUBLIC swarmnet_core Boost::boost PRIVATE nlohmann_json::nlohmann_json)

# Glue: mission in, route out over DDS.
add_library(swarmnet_planner_app STATIC src/planner_app.cpp)
target_include_directories(swarmnet_planner_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarmnet_planner_app PUBLIC swarmnet_planner_core swarmnet_dds)

add_executable(swarm-planner src/main.cpp)
target_link_libraries(swarm-planner PRIVATE swarmnet_planner_app Boost::program_options)
