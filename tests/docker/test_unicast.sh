#!/usr/bin/env bash
# docker test 8: the paper's scenario on a network without multicast (docker/compose.unicast.yaml:
# an internal network, which drops multicast), every container on the DDS configuration that
# scripts/make_dds_config.sh wrote for it (unicast peers: the world and the planner). The report:
# all ten arrived, no collision, no threat entry, success; the network is internal; every
# container ended by itself.
#   tests/docker/test_unicast.sh BUILD_DIR
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
dk_compose_files=(-f "$here/../../docker/compose.unicast.yaml")
source "$here/lib.sh"
dk_init unicast "${1:?usage: test_unicast.sh BUILD_DIR}"
dk_pick_subnet subnet || dk_fail "no free /24 for the project's network"
export SWARM_NET=${subnet%.0/24}
export SWARM_DDS_CONFIG=$dk_out/unicast.xml
bash "$dk_root/scripts/make_dds_config.sh" --interface eth0 --no-check --peers "$SWARM_NET.2,$SWARM_NET.3" --processes 1 \
  --domain "$dk_domain" --out "$SWARM_DDS_CONFIG" 2>"$dk_out/dds-config.log" || { cat "$dk_out/dds-config.log" >&2; dk_fail "make_dds_config.sh failed"; }
grep -q '<AllowMulticast>false</AllowMulticast>' "$SWARM_DDS_CONFIG" || dk_fail "the configuration does not turn multicast off"
dk_log "network $subnet (internal; world $SWARM_NET.2, planner $SWARM_NET.3), config $SWARM_DDS_CONFIG"

dk_fly "lock-step, unicast discovery"
[ -f "$dk_out/out/report.json" ] || { tail -n 20 "$dk_out/compose-up.log" >&2; dk_fail "no report.json (world exit code $world_rc)"; }
dk_expect "network internal" "$(docker network inspect -f '{{.Internal}}' "${dk_project}_swarm")" true
dk_expect_paper_flown
dk_expect_all_ended
