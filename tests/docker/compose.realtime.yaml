# Override of docker/compose.yaml for the docker fault tests: the world runs in real time (so a
# test can act on a container mid-mission) and starts after SWARM_START_TIMEOUT seconds without
# the agents that have not come by then.
services:
  world:
    command: [--scenario, /mission/scenario.yaml, --out, /out, --mode, realtime,
              --start-timeout, "${SWARM_START_TIMEOUT:-30}"]
