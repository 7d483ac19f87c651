# swarm-view: a monitor on the bus that serves a live web page (and replays finished runs).
# The page's files (web/) are built into the binary: it works offline, from any folder.
file(GLOB SWARMNET_WEB_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/*)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp
  COMMAND ${CMAKE_COMMAND} -DWEB=${CMAKE_CURRENT_SOURCE_DIR}/web -DOUT=${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
  DEPENDS ${SWARMNET_WEB_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
  COMMENT "Embedding view/web/ into swarm-view")

# Core: the view's model and the replay loader (no DDS, no HTTP).
add_library(swarmnet_view_core STATIC src/run_view.cpp src/replay.cpp src/view_state.cpp)
target_include_directories(swarmnet_view_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarmnet_view_core PUBLIC swarmnet_core nlohmann_json::nlohmann_json PRIVATE swarmnet_world_core) # the replay reads the report through its schema

# The web server (Boost.Beast) and the glue to the bus.
add_library(swarmnet_view_app STATIC src/http_server.cpp src/view_app.cpp ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp)
target_include_directories(swarmnet_view_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarmnet_view_app PUBLIC swarmnet_view_core swarmnet_dds Boost::boost Threads::Threads)

add_executable(swarm-view src/main.cpp)
target_link_libraries(swarm-view PRIVATE swarmnet_view_app Boost::program_options)
