#!/usr/bin/env bash
# Writes the Cyclone DDS configuration of one host of a swarm that spans several machines
# (docs/hosts.md): which interface DDS binds to, how the hosts find each other (unicast peers, or
# multicast where the network carries it), how many DDS processes this host runs (participant
# indices, hence the UDP ports to open), and the domain. Every setting is written with why.
#
#   scripts/make_dds_config.sh --interface NAME|ADDRESS (--peers HOST,HOST,...|--multicast)
#                              --processes N [--peer-processes M] --domain D [--out FILE] [--no-check]
#
# The interface must exist here and have an IPv4 address; each peer (an address or a name) must
# resolve, and is written as its address. --no-check writes a config for another machine or a
# container: the interface and the peers are written as given (a name is resolved by Cyclone when
# each process starts: a Docker service's name, say).
# Exit 0 with the config on stdout (or in FILE, and the ports to open on stderr), 2 on bad input.
set -euo pipefail

# usage: the synopsis of the header above; --help: the whole header.
usage() { awk '/^#   scripts\/make_dds_config.sh/ { n = 2 } n > 0 { sub(/^# +/, ""); print (n == 2 ? "usage: " : "       ") $0; n-- }' "$0"; }
header() { awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; }
die() { echo "make_dds_config.sh: error: $*" >&2; exit 2; }
iface="" peers="" multicast=0 processes="" peer_processes="" domain="" out="" check=1
need() { [ "$2" -ge 2 ] && [[ "$3" != --* ]] || die "$1 needs a value"; }
while [ $# -gt 0 ]; do
  case "$1" in
    --interface) need "$1" $# "${2-}"; iface=$2; shift 2 ;;
    --peers) need "$1" $# "${2-}"; peers=$2; shift 2 ;;
    --multicast) multicast=1; shift ;;
    --processes) need "$1" $# "${2-}"; processes=$2; shift 2 ;;
    --peer-processes) need "$1" $# "${2-}"; peer_processes=$2; shift 2 ;;
    --domain) need "$1" $# "${2-}"; domain=$2; shift 2 ;;
    --out) need "$1" $# "${2-}"; out=$2; shift 2 ;;
    --no-check) check=0; shift ;;
    -h|--help) header; exit 0 ;;
    *) echo "make_dds_config.sh: error: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
done
[ -n "$iface" ] || die "--interface is missing (a name such as eth0, or this host's IPv4 address)"
[ -n "$peers" ] || [ "$multicast" -eq 1 ] || die "give --peers HOST,HOST,... (unicast discovery) or --multicast"
[ -z "$peers" ] || [ "$multicast" -eq 0 ] || die "--peers and --multicast exclude each other"
[ -n "$processes" ] || die "--processes is missing (the DDS processes this host runs: world, planner, agents, view, fault injectors)"
[[ "$processes" =~ ^[1-9][0-9]{0,2}$ ]] || die "--processes must be a whole number 1..999, got '$processes'"
peer_processes=${peer_processes:-$processes}
[[ "$peer_processes" =~ ^[1-9][0-9]{0,2}$ ]] || die "--peer-processes must be a whole number 1..999, got '$peer_processes'"
[ -n "$domain" ] || die "--domain is missing (the DDS domain id, the same on every host)"
# The domain's ports must stay below 65536: 7400 + 250 d + 11 + 2 x the largest index.
[[ "$domain" =~ ^[0-9]{1,3}$ ]] && [ "$domain" -le 230 ] || die "--domain must be 0..230, got '$domain'"

is_ipv4() {
  [[ "$1" =~ ^([0-9]{1,3})\.([0-9]{1,3})\.([0-9]{1,3})\.([0-9]{1,3})$ ]] || return 1
  local o
  for o in "${BASH_REMATCH[@]:1}"; do [ "$o" -le 255 ] || return 1; done
}

# The interface: by name or by address; checked against this host's own unless --no-check.
if is_ipv4 "$iface"; then
  iface_attr="address=\"$iface\"" iface_addr=$iface iface_name=""
else
  [[ "$iface" =~ ^[A-Za-z0-9_.@:-]{1,15}$ ]] || die "--interface '$iface' is neither an IPv4 address nor an interface name"
  iface_attr="name=\"$iface\"" iface_addr="" iface_name=$iface
fi
if [ "$check" -eq 1 ]; then
  command -v ip >/dev/null || die "the 'ip' command (iproute2) is needed to check --interface (or give --no-check)"
  if [ -n "$iface_name" ]; then
    ip link show dev "$iface_name" >/dev/null 2>&1 ||
      die "--interface $iface_name: no such interface on this host (it has: $(ip -o link show | awk -F': ' '{ sub(/@.*/, "", $2); printf "%s ", $2 }'))"
    iface_addr=$(ip -o -4 addr show dev "$iface_name" | awk '{ sub(/\/.*/, "", $4); print $4; exit }')
    [ -n "$iface_addr" ] || die "--interface $iface_name has no IPv4 address"
    ip -o link show dev "$iface_name" | grep -qE '[<,]UP[,>]' || die "--interface $iface_name is down"
  else
    iface_name=$(ip -o -4 addr show | awk -v a="$iface_addr" '{ split($4, p, "/"); if (p[1] == a) { print $2; exit } }')
    [ -n "$iface_name" ] || die "--interface $iface_addr: no interface of this host has that address"
  fi
fi

# The peers, each resolved to its IPv4 address once, here.
peer_lines=() peer_addrs=()
if [ -n "$peers" ]; then
  IFS=, read -r -a list <<<"$peers"
  for p in "${list[@]}"; do
    [ -n "$p" ] || die "--peers '$peers' has an empty entry"
    [[ "$p" != *:* ]] || die "--peers: '$p': give hosts without a port (Cyclone tries the ports of every participant index)"
    if is_ipv4 "$p"; then
      a=$p
    else
      [[ "$p" =~ ^[A-Za-z0-9]([A-Za-z0-9._-]*[A-Za-z0-9])?$ ]] || die "--peers: '$p' is neither an IPv4 address nor a host name"
    fi
    if [ "$check" -eq 0 ]; then
      a=$p  # written as given: Cyclone resolves a name when each process starts
    elif ! is_ipv4 "$p"; then
      a=$(getent ahostsv4 "$p" 2>/dev/null | awk '{ print $1; exit }') || true
      [ -n "$a" ] || die "--peers: cannot resolve '$p' to an IPv4 address (getent ahostsv4 $p found nothing)"
    fi
    case " ${peer_addrs[*]} " in *" $a "*) continue ;; esac
    if [ "$check" -eq 1 ] && [ "$a" != "$iface_addr" ]; then
      dev=$(ip -o route get "$a" 2>/dev/null | sed -n 's/.* dev \([^ ]*\).*/\1/p')
      [ -n "$dev" ] || die "--peers: no route from this host to '$p' ($a)"
      [ "$dev" = "$iface_name" ] || [ "$dev" = lo ] ||
        die "--peers: '$p' ($a) is reached through $dev, not through --interface $iface_name"
    fi
    peer_addrs+=("$a")
    note=""; [ "$a" = "$p" ] || note=" <!-- $p -->"
    peer_lines+=("        <Peer Address=\"$a\"/>$note")
  done
fi

# Participant indices and the ports they give (Cyclone's DDSI port mapping, defaults PB 7400,
# DG 250, PG 2, offsets d0 0, d1 10, d2 1, d3 11).
# Cyclone takes (and tries peers at) the indices below MaxAutoParticipantIndex: 0 .. max_index,
# room for the busiest host's processes and one spare.
max_index=$(( (processes > peer_processes ? processes : peer_processes) ))
base=$((7400 + 250 * domain))
first=$((base + 10)) last=$((base + 11 + 2 * max_index))
[ "$last" -le 65535 ] || die "domain $domain with $((max_index + 1)) participant indices needs UDP ports up to $last, past 65535: a smaller --domain or fewer processes"
ports="UDP $first-$last (unicast: discovery $first + 2i, data $((first + 1)) + 2i, for participant index i = 0..$max_index)"
[ "$multicast" -eq 0 ] || ports+="; UDP $base (multicast discovery, group 239.255.0.1)"

if [ "$multicast" -eq 1 ]; then
  allow=spdp
  allow_why="multicast for discovery only (SPDP to 239.255.0.1): the hosts find each other on a network that
           carries multicast; data goes unicast to each reader, as a radio frame or a command goes
           to one process anyway, and no host receives traffic it has no reader for"
  mc_attr=' multicast="true"'
else
  allow=false
  allow_why="no multicast at all: it does not cross routed subnets, VPNs, Docker overlay networks or most
           Wi-Fi; the hosts find each other through the peers below, and data goes unicast"
  mc_attr=' multicast="false"'
fi

emit() {
  cat <<XML
<?xml version="1.0" encoding="UTF-8"?>
<!-- swarmnet: domain $domain, $processes DDS process(es) on this host (docs/hosts.md).
     Made by scripts/make_dds_config.sh with ${args[*]}.
     Firewall: open $ports. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <!-- "any": the file applies whatever domain a process joins (Cyclone would fall back to its
       defaults, every interface and multicast, for a domain the file did not name); the ports
       above are those of domain $domain: start every process of the swarm on domain $domain. -->
  <Domain id="any">
    <General>
      <Interfaces>
        <!-- DDS uses this interface only (${iface_name:-$iface}${iface_addr:+, $iface_addr}): it sends on it
             alone and announces its address to the peers. (Cyclone's receiving sockets listen on
             every address of the host, 0.0.0.0: a firewall rule should name the interface.) -->
        <NetworkInterface $iface_attr$mc_attr/>
      </Interfaces>
      <!-- AllowMulticast $allow: $allow_why. -->
      <AllowMulticast>$allow</AllowMulticast>
XML
  [ "$multicast" -eq 0 ] || cat <<XML
      <!-- TTL 1: discovery multicast stays on the link; a router does not carry it elsewhere. -->
      <MulticastTimeToLive>1</MulticastTimeToLive>
XML
  cat <<XML
    </General>
    <Compatibility>
      <!-- single: the participants of one process share its two unicast ports (below), so that
           the firewall has a fixed list; "many" would add one kernel-chosen port per participant. -->
      <ManySocketsMode>single</ManySocketsMode>
    </Compatibility>
    <Discovery>
      <!-- auto: each process takes the lowest free participant index i on this host, and with it
           the fixed ports $first + 2i and $((first + 1)) + 2i of domain $domain. Without an index
           ("none") the ports would be the kernel's random ones: no firewall rule, and no peer
           could be found by its host alone. -->
      <ParticipantIndex>auto</ParticipantIndex>
      <!-- $((max_index + 1)): indices 0..$max_index (Cyclone takes those below this number), room for the $(( processes > peer_processes ? processes : peer_processes )) DDS processes of the busiest host
           (this one: $processes, a peer: $peer_processes), and a spare for a process restarted before
           its predecessor's ports are free. A process that finds no free index fails to start
           ("Failed to find a free participant index"). Each peer below is tried at the ports of
           every index 0..$max_index, so the peers' processes must fit in it too. -->
      <MaxAutoParticipantIndex>$((max_index + 1))</MaxAutoParticipantIndex>
XML
  if [ ${#peer_lines[@]} -gt 0 ]; then
    cat <<XML
      <!-- Unicast discovery: each process announces itself (SPDP) to these hosts, at the ports
           of every participant index above; a process that hears an announcement answers it, so
           a host that starts later is found at once. -->
      <Peers>
$(printf '%s\n' "${peer_lines[@]}")
      </Peers>
XML
  fi
  cat <<XML
      <!-- Announce every second (Cyclone's default: 30 s): a host whose link came back, or whose
           first announcements were lost, is found again within a second. Cost: one small
           packet a second to each peer port ($(( ${#peer_addrs[@]} > 0 ? ${#peer_addrs[@]} : 1 )) host(s) x $((max_index + 1)) indices) per process. -->
      <SPDPInterval>1s</SPDPInterval>
    </Discovery>
  </Domain>
</CycloneDDS>
XML
}
# The options as the header comment says them (an XML comment may not hold a double hyphen).
args=("interface=$iface")
[ -z "$peers" ] || args+=("peers=$peers")
[ "$multicast" -eq 0 ] || args+=(multicast)
args+=("processes=$processes")
[ "$peer_processes" = "$processes" ] || args+=("peer-processes=$peer_processes")
args+=("domain=$domain")
[ "$check" -eq 1 ] || args+=(no-check)
if [ -n "$out" ]; then
  mkdir -p "$(dirname "$out")" || die "--out $out: cannot make its folder"
  emit >"$out" || die "--out $out: cannot write it"
  echo "make_dds_config.sh: wrote $out (domain $domain, interface $iface${iface_addr:+ $iface_addr}${peers:+, peers ${peer_addrs[*]}}); open $ports" >&2
else
  emit
fi
