# Every topic of the system. idlc generates the C types into the build tree; the generated .c files
# are compiled once, as C, into the static library swarmnet_msgs.
set(SWARMNET_IDL_FILES
  Geometry.idl
  Mission.idl
  Route.idl
  ThreatPicture.idl
  UavState.idl
  SteeringCommand.idl
  WorldUavState.idl
  HitEvent.idl
  SwarmStatus.idl
  Slot.idl
  FaultEvent.idl)
list(TRANSFORM SWARMNET_IDL_FILES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)

idlc_generate(TARGET swarmnet_idl_gen FILES ${SWARMNET_IDL_FILES}
              INCLUDES ${CMAKE_CURRENT_SOURCE_DIR} WARNINGS no-implicit-extensibility)

add_library(swarmnet_msgs STATIC)
# PRIVATE: the generated sources are compiled here and nowhere else.
target_link_libraries(swarmnet_msgs PRIVATE swarmnet_idl_gen)
target_include_directories(swarmnet_msgs PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(swarmnet_msgs PUBLIC CycloneDDS::ddsc)
