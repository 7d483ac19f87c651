# swarmnet_core: plain C++ (geometry, scenario) with no DDS, for the core classes and their tests.
add_library(swarmnet_core STATIC
  src/geometry.cpp
  src/scenario.cpp
  src/scenario_check.cpp
  src/params.cpp
  src/plain_threats.cpp
  src/interest.cpp
  src/logging.cpp
  src/output_util.cpp
  src/svg_writer.cpp
  src/swarm_picture.cpp)
target_include_directories(swarmnet_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarmnet_core PUBLIC Eigen3::Eigen spdlog::spdlog PRIVATE yaml-cpp)

# swarmnet_dds: the RAII layer over the Cyclone C API, the named QoS, IDL <-> core conversions.
add_library(swarmnet_dds STATIC
  src/dds.cpp
  src/qos.cpp
  src/convert.cpp
  src/shutdown.cpp)
target_include_directories(swarmnet_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarmnet_dds PUBLIC swarmnet_core swarmnet_msgs CycloneDDS::ddsc Threads::Threads)
