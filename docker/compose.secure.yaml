# DDS Security for the containers (docs/security.md): every service authenticates with its own
# identity and may publish and subscribe only what its role does. Make the material first, then
# give both files to compose:
#
#   scripts/make_security.sh runs/docker-security
#   SWARM_SECURITY=$PWD/runs/docker-security \
#     docker-compose -f docker/compose.yaml -f docker/compose.secure.yaml up --scale agent=10
#
# The material is mounted read-only at the same absolute path (its configuration fragments name
# their files by that path; the image holds Cyclone's security plug-ins where the host has them).
# The scaled agents, all alike, share the "agent" identity (agents with --id auto).
services:
  world:
    environment:
      CYCLONEDDS_URI: "file:///opt/swarmnet/etc/cyclonedds.xml,file://${SWARM_SECURITY:?set SWARM_SECURITY to the folder scripts/make_security.sh made}/world.xml"
    volumes:
      - ${SWARM_SECURITY}:${SWARM_SECURITY}:ro
  planner:
    environment:
      CYCLONEDDS_URI: "file:///opt/swarmnet/etc/cyclonedds.xml,file://${SWARM_SECURITY}/planner.xml"
    volumes:
      - ${SWARM_SECURITY}:${SWARM_SECURITY}:ro
  agent:
    environment:
      CYCLONEDDS_URI: "file:///opt/swarmnet/etc/cyclonedds.xml,file://${SWARM_SECURITY}/agent.xml"
    volumes:
      - ${SWARM_SECURITY}:${SWARM_SECURITY}:ro
