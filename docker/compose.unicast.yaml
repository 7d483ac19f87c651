# The swarm on a network without multicast, flying on unicast discovery (docs/docker.md, "Without
# multicast"; docs/hosts.md). Give it to compose after docker/compose.yaml, from the repository root:
#
#   scripts/make_dds_config.sh --interface eth0 --no-check --peers 10.213.251.2,10.213.251.3 \
#     --processes 1 --domain 0 --out runs/docker-unicast.xml
#   SWARM_DDS_CONFIG=$PWD/runs/docker-unicast.xml \
#     docker-compose -f docker/compose.yaml -f docker/compose.unicast.yaml up --scale agent=10
#
# The project's network is `internal: true`: Docker's isolation rule drops every packet whose
# destination is outside the subnet, multicast (239.255.0.1) included, as a routed network, an
# overlay or most Wi-Fi would; unicast between the containers passes. The container config's
# multicast discovery finds nobody there (docs/docker.md), so every container gets the one
# make_dds_config.sh wrote instead: no multicast, the world and the planner (fixed addresses .2 and
# .3, the others from .128/25) as the peers. An agent announces itself to those two; they answer,
# so each agent finds them and nobody else (comms radio needs no more: the world is the radio).
# --interface eth0 --no-check: the config is for the containers, whose only interface is eth0;
# --processes 1: one DDS process in each container (participant index 0).
#
# Settings (environment, or docker/.env):
#   SWARM_DDS_CONFIG  the file make_dds_config.sh wrote (required)
#   SWARM_NET         the first three numbers of a /24 no other network of this machine uses
#                     (default 10.213.251), the peers' addresses in SWARM_DDS_CONFIG
# Not combinable with docker/compose.star.yaml or docker/compose.secure.yaml as they are: each sets
# CYCLONEDDS_URI.
x-unicast: &unicast
  CYCLONEDDS_URI: file:///opt/swarmnet/etc/unicast.xml
services:
  world:
    environment: *unicast
    volumes:
      - ${SWARM_DDS_CONFIG:?set SWARM_DDS_CONFIG to the file scripts/make_dds_config.sh wrote}:/opt/swarmnet/etc/unicast.xml:ro
    networks:
      swarm:
        ipv4_address: ${SWARM_NET:-10.213.251}.2
  planner:
    environment: *unicast
    volumes:
      - ${SWARM_DDS_CONFIG}:/opt/swarmnet/etc/unicast.xml:ro
    networks:
      swarm:
        ipv4_address: ${SWARM_NET:-10.213.251}.3
  agent:
    environment: *unicast
    volumes:
      - ${SWARM_DDS_CONFIG}:/opt/swarmnet/etc/unicast.xml:ro

networks:
  swarm:
    internal: true
    ipam:
      config:
        - subnet: ${SWARM_NET:-10.213.251}.0/24
          ip_range: ${SWARM_NET:-10.213.251}.128/25
