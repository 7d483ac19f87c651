#!/usr/bin/env bash
# Makes the DDS Security material of a swarm (OMG DDS Security 1.1, Cyclone's built-in plugins):
# an identity CA and a permissions CA, an identity (EC prime256v1 key and certificate) per role,
# the governance document and one permissions document per role, both signed (S/MIME) by the
# permissions CA, and one Cyclone configuration fragment per role that points at its own files.
#   scripts/make_security.sh DIR [--uavs N] [--days D]
# Roles: world, planner, agent-1..agent-N (each agent its own identity), agent (for agents that
# take any free slot, e.g. the scaled compose service), fault (the fault injector), monitor (read-only). What each role may publish and subscribe is the table of
# docs/architecture.md; docs/security.md says why and how to rotate. Exit 0, or 2 on bad input.
# DIR/<role>.xml is the role's fragment: give it to the process after the loopback config, e.g.
#   CYCLONEDDS_URI="file://config/cyclonedds-loopback.xml,file://DIR/world.xml" swarm-world ...
set -euo pipefail

usage() { echo "usage: scripts/make_security.sh DIR [--uavs N] [--days D]"; }
die() { echo "make_security.sh: error: $*" >&2; usage >&2; exit 2; }
dir="" uavs=10 days=3650
while [ $# -gt 0 ]; do
  case $1 in
    --uavs) [ $# -ge 2 ] || die "--uavs needs a number"; uavs=$2; shift 2 ;;
    --days) [ $# -ge 2 ] || die "--days needs a number"; days=$2; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    --*) die "unknown option '$1'" ;;
    *) [ -z "$dir" ] || die "one DIR only, got '$dir' and '$1'"; dir=$1; shift ;;
  esac
done
[ -n "$dir" ] || die "DIR is missing"
[[ "$uavs" =~ ^[0-9]{1,5}$ ]] && [ "$uavs" -ge 1 ] && [ "$uavs" -le 10000 ] || die "--uavs must be a whole number 1..10000, got '$uavs'"
[[ "$days" =~ ^[0-9]{1,5}$ ]] && [ "$days" -ge 1 ] || die "--days must be a whole number of days >= 1, got '$days'"
command -v openssl >/dev/null || die "openssl is needed (apt-get install openssl)"
# Cyclone's security plugins: Debian ships them in libddsc0debian's private folder.
plugins=""
for d in /usr/lib/x86_64-linux-gnu/libddsc0debian /usr/lib/aarch64-linux-gnu/libddsc0debian /usr/lib/*/libddsc0debian; do
  if [ -f "$d/libdds_security_auth.so" ]; then plugins=$d; break; fi
done
[ -n "$plugins" ] || die "Cyclone's DDS Security plugins (libdds_security_*.so, Debian package libddsc0debian) are not installed"

mkdir -p "$dir"
dir=$(cd "$dir" && pwd)
umask 077
cd "$dir"
ssl() { openssl "$@" 2>/dev/null; }
key() { ssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:prime256v1 -out "$1"; }
# Subject of a role's certificate, and the same name as the permissions document writes it.
subject() { echo "/C=NL/O=swarmnet/OU=$1/CN=$1"; }
subject_name() { echo "CN=$1,OU=$1,O=swarmnet,C=NL"; }

# The two CAs (self-signed).
key identity_ca.key
ssl req -x509 -new -key identity_ca.key -out identity_ca.pem -days "$days" -subj "/C=NL/O=swarmnet/CN=swarmnet identity CA"
key permissions_ca.key
ssl req -x509 -new -key permissions_ca.key -out permissions_ca.pem -days "$days" -subj "/C=NL/O=swarmnet/CN=swarmnet permissions CA"

sign() { ssl smime -sign -in "$1" -text -out "$2" -signer permissions_ca.pem -inkey permissions_ca.key; }

# Governance: no unauthenticated participant, join access control, discovery and liveliness
# encrypted, every topic's data encrypted and its submessages signed, read and write access control.
cat > governance.xml <<'XML'
<?xml version="1.0" encoding="utf-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="https://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>230</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>swarmnet_*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>SIGN</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
XML
sign governance.xml governance.p7s

# topics LIST: the <topic> elements of a rule.
topics() { local t; for t in "$@"; do printf '          <topic>%s</topic>\n' "$t"; done; }
# permissions ROLE "PUBLISHED..." "SUBSCRIBED...": the role's permissions document, signed.
permissions() {
  local role=$1 pub=$2 sub=$3 not_after
  not_after=$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)
  {
    cat <<XML
<?xml version="1.0" encoding="utf-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="https://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$role">
      <subject_name>$(subject_name "$role")</subject_name>
      <validity><not_before>$(date -u -d '-1 day' +%Y-%m-%dT%H:%M:%S)</not_before><not_after>$not_after</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>230</max></id_range></domains>
XML
    if [ -n "$pub" ]; then
      # shellcheck disable=SC2086
      printf '        <publish>\n          <topics>\n%s\n          </topics>\n          <partitions><partition>*</partition></partitions>\n        </publish>\n' "$(topics $pub)"
    fi
    if [ -n "$sub" ]; then
      # shellcheck disable=SC2086
      printf '        <subscribe>\n          <topics>\n%s\n          </topics>\n          <partitions><partition>*</partition></partitions>\n        </subscribe>\n' "$(topics $sub)"
    fi
    cat <<XML
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
XML
  } > "$role.permissions.xml"
  sign "$role.permissions.xml" "$role.permissions.p7s"
}

# identity ROLE: the role's key and certificate, signed by the identity CA; and its fragment.
identity() {
  local role=$1
  key "$role.key"
  ssl req -new -key "$role.key" -out "$role.csr" -subj "$(subject "$role")"
  ssl x509 -req -in "$role.csr" -CA identity_ca.pem -CAkey identity_ca.key -CAcreateserial -days "$days" -out "$role.pem"
  rm -f "$role.csr"
  cat > "$role.xml" <<XML
<CycloneDDS>
  <Domain id="any">
    <Security>
      <Authentication>
        <Library path="$plugins/libdds_security_auth.so" initFunction="init_authentication" finalizeFunction="finalize_authentication"/>
        <IdentityCA>file:$dir/identity_ca.pem</IdentityCA>
        <IdentityCertificate>file:$dir/$role.pem</IdentityCertificate>
        <PrivateKey>file:$dir/$role.key</PrivateKey>
      </Authentication>
      <Cryptographic>
        <Library path="$plugins/libdds_security_crypto.so" initFunction="init_crypto" finalizeFunction="finalize_crypto"/>
      </Cryptographic>
      <AccessControl>
        <Library path="$plugins/libdds_security_ac.so" initFunction="init_access_control" finalizeFunction="finalize_access_control"/>
        <PermissionsCA>file:$dir/permissions_ca.pem</PermissionsCA>
        <Governance>file:$dir/governance.p7s</Governance>
        <Permissions>file:$dir/$role.permissions.p7s</Permissions>
      </AccessControl>
    </Security>
  </Domain>
</CycloneDDS>
XML
}

# What each role publishes and subscribes (docs/architecture.md, "Processes").
all="swarmnet_mission swarmnet_route swarmnet_threat_picture swarmnet_uav_state swarmnet_world_state swarmnet_radio_frame
swarmnet_steering_command swarmnet_slot_request swarmnet_slot_grant swarmnet_swarm_status
swarmnet_hit_event swarmnet_fault_event"
world_pub="swarmnet_mission swarmnet_threat_picture swarmnet_slot_grant swarmnet_world_state swarmnet_radio_frame swarmnet_swarm_status swarmnet_hit_event"
world_sub="swarmnet_slot_request swarmnet_steering_command swarmnet_route swarmnet_fault_event"
planner_pub="swarmnet_route"
planner_sub="swarmnet_mission swarmnet_threat_picture swarmnet_swarm_status"
agent_pub="swarmnet_slot_request swarmnet_uav_state swarmnet_steering_command"
agent_sub="swarmnet_mission swarmnet_threat_picture swarmnet_slot_grant swarmnet_route swarmnet_world_state swarmnet_radio_frame swarmnet_uav_state swarmnet_swarm_status"
fault_pub="swarmnet_fault_event"
fault_sub="swarmnet_swarm_status"

identity world;   permissions world "$world_pub" "$world_sub"
identity planner; permissions planner "$planner_pub" "$planner_sub"
identity fault;   permissions fault "$fault_pub" "$fault_sub"
identity monitor; permissions monitor "" "$all"
# "agent": one identity for agents that take any free slot (swarm-agent --id auto: the scaled agent
# service of docker/compose.secure.yaml, whose containers are all alike); agent-i: the agent of UAV i.
identity agent;   permissions agent "$agent_pub" "$agent_sub"
for ((i = 1; i <= uavs; i++)); do
  identity "agent-$i"; permissions "agent-$i" "$agent_pub" "$agent_sub"
done
rm -f identity_ca.srl
chmod 755 "$dir"; chmod 644 "$dir"/*.pem "$dir"/*.p7s "$dir"/*.xml # the keys stay 600
echo "security material for world, planner, fault, monitor, agent and agent-1..agent-$uavs in $dir"
