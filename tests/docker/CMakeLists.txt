# Docker tests (label docker): the swarm as containers (docker/compose.yaml, image from docker/build.sh)
# on a network of their own. Each test builds the image from this build tree under a tag of its own,
# uses its own compose project and DDS domain, and removes every container, network and tag it made,
# also when it fails. Skipped (exit 77) where no Docker daemon or compose answers. docs/docker.md.
foreach(name paper kill partition scale secure view star unicast stack)
  add_test(NAME docker_${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(docker_${name} PROPERTIES LABELS docker SKIP_RETURN_CODE 77 TIMEOUT 420 RESOURCE_LOCK swarmnet_docker)
endforeach()
