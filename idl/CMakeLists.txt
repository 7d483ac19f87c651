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
  RadioFrame.idl
  HitEvent.idl
  SwarmStatus.idl
  Slot.idl
  FaultEvent.idl)
# The topic types (the rest are nested value types). All are @final: the one extensibility that
# Cyclone 0.10.2 offers as XCDR1, which every DDS decodes (docs/architecture.md, docs/interop.md).
set(SWARMNET_TOPIC_TYPES Mission Route ThreatPicture UavState SteeringCommand WorldUavState RadioFrame HitEvent
  SwarmStatus SlotRequest SlotGrant FaultEvent)

# bench/wiretype.sh only: the topic types as they were before issue 13, @appendable, which Cyclone
# 0.10.2 writes as XCDR2 only (Fast DDS 2.x cannot read them: docs/interop.md). The
# IDL is rewritten into the build tree; the named QoS then ask for XCDR2 (common/src/qos.cpp).
option(SWARMNET_WIRE_APPENDABLE "bench only: @appendable topic types, XCDR2 on the wire (the types before issue 13)" OFF)
set(idl_dir ${CMAKE_CURRENT_SOURCE_DIR})
if(SWARMNET_WIRE_APPENDABLE)
  set(idl_dir ${CMAKE_CURRENT_BINARY_DIR}/appendable)
  string(JOIN "|" topic_types ${SWARMNET_TOPIC_TYPES})
  foreach(f IN LISTS SWARMNET_IDL_FILES)
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${f})
    file(READ ${CMAKE_CURRENT_SOURCE_DIR}/${f} text)
    string(REGEX REPLACE "@final([ \t\r\n]+struct[ \t]+(${topic_types})[ \t\r\n{])" "@appendable\\1" text "${text}")
    file(WRITE ${idl_dir}/${f}.tmp "${text}")
    configure_file(${idl_dir}/${f}.tmp ${idl_dir}/${f} COPYONLY)
  endforeach()
endif()
list(TRANSFORM SWARMNET_IDL_FILES PREPEND ${idl_dir}/)
# The IDL the other vendors' types are generated from too (tools/interop: fastddsgen).
set(SWARMNET_IDL_FILES ${SWARMNET_IDL_FILES} PARENT_SCOPE)
set(SWARMNET_IDL_DIR ${idl_dir} PARENT_SCOPE)

# No idlc warning is turned off: in particular a struct without an extensibility annotation is
# warned about (implicit-extensibility), so that every type keeps saying @final.
idlc_generate(TARGET swarmnet_idl_gen FILES ${SWARMNET_IDL_FILES} INCLUDES ${idl_dir})

add_library(swarmnet_msgs STATIC)
# PRIVATE: the generated sources are compiled here and nowhere else.
target_link_libraries(swarmnet_msgs PRIVATE swarmnet_idl_gen)
target_include_directories(swarmnet_msgs PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(swarmnet_msgs PUBLIC CycloneDDS::ddsc)
if(SWARMNET_WIRE_APPENDABLE)
  target_compile_definitions(swarmnet_msgs PUBLIC SWARMNET_WIRE_APPENDABLE=1)
endif()
