# The swarm under Docker's swarm mode (docs/docker.md, "Swarm mode"): one stack, on an overlay
# network, which carries no multicast, so every service flies on unicast discovery with the
# configuration make_dds_config.sh wrote, the world's and the planner's tasks as peers
# (tasks.world, tasks.planner: endpoint_mode dnsrr, a task's own address). Cyclone resolves a
# peer once, when a process starts: deploy the world alone, then scale in the planner, then the
# agents (the world answers each agent's announcement):
#
#   scripts/make_dds_config.sh --interface eth0 --no-check --peers tasks.world,tasks.planner \
#     --processes 1 --domain 0 --out runs/stack-dds.xml
#   export SWARM_DDS_CONFIG=$PWD/runs/stack-dds.xml SWARM_SCENARIO=$PWD/scenarios/paper2012.yaml SWARM_OUT=$PWD/runs/stack
#   SWARM_AGENTS=0 SWARM_PLANNERS=0 docker stack deploy -c docker/stack.yaml swarmnet
#   docker service scale swarmnet_planner=1     # once the world logs "mission ... published"
#   docker service scale swarmnet_agent=10      # once the planner logs "planner up"
#   docker service logs -f swarmnet_world       # until "report, trajectories and pictures written"
#   docker stack rm swarmnet
#
# On several machines (docker swarm join): the image must be on every node (or in a registry the
# nodes reach), the scenario on the world's node; the output folder is that node's. Every task
# runs once (restart_policy none): a run ends with the world's report, as with compose.
# Settings: SWARM_DDS_CONFIG (required), SWARM_SCENARIO, SWARM_OUT (absolute paths), SWARM_DOMAIN,
# SWARM_IMAGE, SWARM_UID/GID, SWARM_LOG_LEVEL, SWARM_AGENTS (replicas, default 10), SWARM_PLANNERS
# (default 1). No port is published (the routing mesh would publish it on every interface).
version: "3.8"
x-swarm: &swarm
  image: ${SWARM_IMAGE:-swarmnet:local}
  user: "${SWARM_UID:-0}:${SWARM_GID:-0}"
  networks: [swarm]
  environment:
    CYCLONEDDS_URI: file:///opt/swarmnet/etc/dds.xml
  configs:
    - source: dds
      target: /opt/swarmnet/etc/dds.xml
      mode: 0444
services:
  world:
    <<: *swarm
    entrypoint: [/opt/swarmnet/lib/ld.so, --library-path, /opt/swarmnet/lib, /opt/swarmnet/bin/swarm-world,
                 --domain, "${SWARM_DOMAIN:-0}", --log-level, "${SWARM_LOG_LEVEL:-info}"]
    command: [--scenario, /mission/scenario.yaml, --out, /out, --start-timeout, "60"]
    volumes:
      - type: bind
        source: ${SWARM_SCENARIO:?set SWARM_SCENARIO to the scenario file (absolute path)}
        target: /mission/scenario.yaml
        read_only: true
      - type: bind
        source: ${SWARM_OUT:?set SWARM_OUT to the output folder (absolute path, existing)}
        target: /out
    deploy:
      endpoint_mode: dnsrr
      restart_policy:
        condition: none
  planner:
    <<: *swarm
    entrypoint: [/opt/swarmnet/lib/ld.so, --library-path, /opt/swarmnet/lib, /opt/swarmnet/bin/swarm-planner,
                 --domain, "${SWARM_DOMAIN:-0}", --log-level, "${SWARM_LOG_LEVEL:-info}"]
    command: []
    deploy:
      endpoint_mode: dnsrr
      replicas: ${SWARM_PLANNERS:-1}
      restart_policy:
        condition: none
  agent:
    <<: *swarm
    entrypoint: [/opt/swarmnet/lib/ld.so, --library-path, /opt/swarmnet/lib, /opt/swarmnet/bin/swarm-agent,
                 --domain, "${SWARM_DOMAIN:-0}", --log-level, "${SWARM_LOG_LEVEL:-info}"]
    command: [--id, auto]
    deploy:
      replicas: ${SWARM_AGENTS:-10}
      restart_policy:
        condition: none

configs:
  dds:
    file: ${SWARM_DDS_CONFIG:?set SWARM_DDS_CONFIG to the file scripts/make_dds_config.sh wrote}

networks:
  swarm:
    driver: overlay
