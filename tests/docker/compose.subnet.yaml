# Override of docker/compose.yaml for the partition test: the project's network gets a subnet of
# its own (SWARM_TEST_SUBNET, picked free by the test), so that a container reconnected with
# `docker network connect --ip` comes back with the address it had.
networks:
  swarm:
    ipam:
      config:
        - subnet: ${SWARM_TEST_SUBNET}
