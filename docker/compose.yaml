# The swarm as containers: one world, one planner and a scalable agent service, on a bridge network
# of their own (the project's: DDS discovery multicast stays on it; docs/docker.md). Build the image
# first with docker/build.sh [BUILD_DIR], then, from the repository root:
#
#   docker-compose -f docker/compose.yaml up --scale agent=10      (or: docker compose -f ...)
#
# and the report is in runs/docker/. `... down` removes the stopped containers and the network.
#
# Settings (environment, or docker/.env, which docker/build.sh writes):
#   SWARM_DOMAIN     DDS domain id (default 0)
#   SWARM_SCENARIO   scenario file mounted into the world (default ../scenarios/paper2012.yaml;
#                    a relative path is relative to this folder)
#   SWARM_OUT        output folder for report.json, trajectories.csv and the SVGs (default ../runs/docker;
#                    it must exist and be writable by SWARM_UID)
#   SWARM_UID/GID    user the containers run as (default 0, root; build.sh sets the building user)
#   SWARM_LOG_LEVEL  log level of every process (default info)
#   SWARM_IMAGE      image (default swarmnet:local)
#   SWARM_VIEW_PORT  host port (on 127.0.0.1) of the live view, profile `view` (default 8080)
# Agents take their UAV with --id auto (the world hands out free slots), so the agent service
# scales; agents and planner exit by themselves when the world's run finishes.

x-swarm: &swarm
  image: ${SWARM_IMAGE:-swarmnet:local}
  user: "${SWARM_UID:-0}:${SWARM_GID:-0}"
  restart: "no"
  stop_grace_period: 5s
  networks: [swarm]

services:
  world:
    <<: *swarm
    entrypoint: [/opt/swarmnet/lib/ld.so, --library-path, /opt/swarmnet/lib, /opt/swarmnet/bin/swarm-world,
                 --domain, "${SWARM_DOMAIN:-0}", --log-level, "${SWARM_LOG_LEVEL:-info}"]
    command: [--scenario, /mission/scenario.yaml, --out, /out]
    # started last, so that its start timeout (30 s) does not run while compose creates the others
    depends_on: [planner, agent]
    volumes:
      - ${SWARM_SCENARIO:-../scenarios/paper2012.yaml}:/mission/scenario.yaml:ro
      - ${SWARM_OUT:-../runs/docker}:/out

  planner:
    <<: *swarm
    entrypoint: [/opt/swarmnet/lib/ld.so, --library-path, /opt/swarmnet/lib, /opt/swarmnet/bin/swarm-planner,
                 --domain, "${SWARM_DOMAIN:-0}", --log-level, "${SWARM_LOG_LEVEL:-info}"]
    command: []

  agent:
    <<: *swarm
    entrypoint: [/opt/swarmnet/lib/ld.so, --library-path, /opt/swarmnet/lib, /opt/swarmnet/bin/swarm-agent,
                 --domain, "${SWARM_DOMAIN:-0}", --log-level, "${SWARM_LOG_LEVEL:-info}"]
    command: [--id, auto]
    scale: 10             # the paper's ten UAVs; --scale agent=N overrides

  # The live view (swarm-view), with the profile `view`:
  #   docker-compose -f docker/compose.yaml --profile view up --scale agent=10
  # then http://127.0.0.1:${SWARM_VIEW_PORT:-8080}/ on the host. It serves on the container's
  # network; the port is published on the host's loopback only. It stays up after the run
  # (`... down` stops it).
  view:
    <<: *swarm
    profiles: [view]
    entrypoint: [/opt/swarmnet/lib/ld.so, --library-path, /opt/swarmnet/lib, /opt/swarmnet/bin/swarm-view,
                 --domain, "${SWARM_DOMAIN:-0}", --log-level, "${SWARM_LOG_LEVEL:-info}"]
    command: [--bind, 0.0.0.0, --port, "8080"]
    ports:
      - "127.0.0.1:${SWARM_VIEW_PORT:-8080}:8080"

networks:
  swarm:
    # A plain bridge. Not `internal: true`: on an internal network Docker's isolation rule drops every
    # packet whose destination is outside the subnet, multicast included, and Cyclone's discovery
    # with it. The containers never address anything but each other (docker/cyclonedds-container.xml).
    driver: bridge
