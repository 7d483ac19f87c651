# swarm-interop-fastdds: a reader of the swarm written against eProsima Fast DDS (a second DDS
# vendor), its types generated at build time by fastddsgen from the same idl/ as Cyclone's. Linked
# against Fast DDS alone (no Cyclone, no swarmnet library): what it decodes, any DDS can. Used by
# the interop test (tests/integration/test_interop.cpp, ctest -L interop); docs/interop.md.
# Without fastddsgen, Fast DDS or Fast CDR (scripts/setup.sh installs them) it is not built and
# the test says it skipped.
find_program(SWARMNET_FASTDDSGEN fastddsgen)
find_package(fastcdr QUIET)
find_package(fastrtps QUIET)
if(NOT SWARMNET_FASTDDSGEN OR NOT fastcdr_FOUND OR NOT fastrtps_FOUND)
  message(STATUS "swarm-interop-fastdds: not built (needs fastddsgen, libfastrtps-dev and libfastcdr-dev: scripts/setup.sh)")
  return()
endif()
message(STATUS "swarm-interop-fastdds: Fast DDS ${fastrtps_VERSION}, ${SWARMNET_FASTDDSGEN}")

# fastddsgen writes X.h, X.cxx, XPubSubTypes.h and XPubSubTypes.cxx for each IDL file, here in the
# build tree (never in git). One run for all files: the JVM starts once.
set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/fastdds_types)
set(gen_sources)
foreach(idl IN LISTS SWARMNET_IDL_FILES)
  get_filename_component(base ${idl} NAME_WE)
  list(APPEND gen_sources ${gen_dir}/${base}.cxx ${gen_dir}/${base}PubSubTypes.cxx)
endforeach()
add_custom_command(
  OUTPUT ${gen_sources}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}/tmp
  COMMAND ${SWARMNET_FASTDDSGEN} -replace -cs -I ${SWARMNET_IDL_DIR} -d ${gen_dir} -t ${gen_dir}/tmp ${SWARMNET_IDL_FILES}
  COMMAND ${CMAKE_COMMAND} -DDIR=${gen_dir} -P ${CMAKE_CURRENT_SOURCE_DIR}/guard_macros.cmake
  DEPENDS ${SWARMNET_IDL_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/guard_macros.cmake
  COMMENT "fastddsgen: the Fast DDS types of idl/"
  VERBATIM)

# The generated code is compiled as it comes (its warnings are not ours to fix).
add_library(swarmnet_fastdds_types STATIC ${gen_sources})
target_include_directories(swarmnet_fastdds_types PUBLIC ${gen_dir})
target_compile_options(swarmnet_fastdds_types PRIVATE -w)
target_link_libraries(swarmnet_fastdds_types PUBLIC fastrtps fastcdr)

add_executable(swarm-interop-fastdds src/main.cpp src/fastdds_reader.cpp)
target_link_libraries(swarm-interop-fastdds PRIVATE swarmnet_fastdds_types Boost::program_options spdlog::spdlog
  nlohmann_json::nlohmann_json)
