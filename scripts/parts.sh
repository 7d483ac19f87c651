# One host's share of a swarm that spans several machines (sourced by run_swarm.sh, not run;
# docs/hosts.md): --part world (the world, the planner, optionally the view) or --part agents
# --ids A-B, each on a DDS configuration of its own (--dds-config FILE, or one made here from
# --interface/--peers by scripts/make_dds_config.sh).

# parts_check: the options that a part excludes or needs; run after the common checks, before
# anything starts (uses run_swarm.sh's variables and die).
parts_check() {
  local o
  if [ -n "$dds_config" ]; then
    [ -f "$dds_config" ] || die "--dds-config $dds_config: no such file"
    [ -z "$interface$peers" ] || die "--dds-config excludes --interface and --peers (the file says both)"
  fi
  [ -z "$peers" ] || [ -n "$interface" ] || die "--peers needs --interface (the interface DDS binds to on this host)"
  [ -n "$ids" ] && [ "$part" != agents ] && die "--ids is for --part agents"
  [ "$discovery" != star ] || [ -z "$dds_config$interface" ] ||
    die "--discovery star makes its own peers (127.0.0.1): not with --dds-config or --interface"
  if [ -z "$part" ]; then
    return 0
  fi
  case "$part" in world|agents) ;; *) die "--part must be world or agents, got '$part'" ;; esac
  [ -n "$dds_config$interface" ] ||
    die "--part $part: give the host's DDS configuration, --dds-config FILE (scripts/make_dds_config.sh) or --interface IF --peers HOST,..."
  [ -n "$interface" ] && [ -z "$peers" ] && die "--part $part --interface $interface: give --peers HOST,... too (the other hosts)"
  # The domain: every host must be on the same one, so it is never leased here.
  if [ -z "$domain" ] && [ -n "$dds_config" ]; then
    domain=$(sed -n 's/.*<!-- swarmnet: domain \([0-9]*\),.*/\1/p' "$dds_config" | head -n 1)
  fi
  [ -n "$domain" ] || die "--part $part: give --domain N, the same on every host (or a --dds-config made by make_dds_config.sh, which names it)"
  [ -z "$loss" ] || die "--loss is for one host (it replaces the DDS configuration)"
  [ -z "$storm" ] || die "--storm is for one host"
  [ "$order" = normal ] || die "--start-order is for one host: the hosts start in whatever order their users start them"
  if [ "$secure" -eq 1 ] && [ -z "$secure_dir" ]; then
    die "--part $part --secure needs DIR: the material made once (scripts/make_security.sh) and copied to every host"
  fi
  if [ "$part" = agents ]; then
    for o in "${!world_only[@]}"; do die "$o is an option of the world's host (--part world), not of --part agents"; done
  fi
}

# parts_ids: the UAV range of this host (ids_from, ids_to), and the faults it may inject; once the
# scenario's UAV count is known.
parts_ids() {
  local f who
  ids_from=1 ids_to=$uavs
  if [ "$part" = agents ]; then
    if [ -n "$ids" ]; then
      [[ "$ids" =~ ^([1-9][0-9]*)-([1-9][0-9]*)$ || "$ids" =~ ^([1-9][0-9]*)$ ]] || die "--ids takes A-B or A (UAV ids), got '$ids'"
      ids_from=${BASH_REMATCH[1]} ids_to=${BASH_REMATCH[2]:-${BASH_REMATCH[1]}}
      [ "$ids_from" -le "$ids_to" ] || die "--ids $ids: the first id is larger than the last"
      [ "$ids_to" -le "$uavs" ] || die "--ids $ids: the scenario has UAVs 1..$uavs"
    fi
  fi
  [ -n "$part" ] || return 0
  for f in "${faults[@]}"; do
    who=${f#* }; who=${who%@*}
    if [ "$part" = world ] && [[ "$who" =~ ^[0-9]+$ ]]; then
      die "fault '$f': UAV $who flies on an agents host: inject it there (--part agents)"
    fi
    if [ "$part" = agents ]; then
      [[ "$who" =~ ^[0-9]+$ ]] || die "fault '$f': the $who runs on the world's host (--part world)"
      [ "$who" -ge "$ids_from" ] && [ "$who" -le "$ids_to" ] || die "fault '$f': this host flies UAVs $ids_from-$ids_to"
    fi
  done
}

# parts_dds_config: the base configuration of this host's processes (sets base_uri): --dds-config
# as given, or one made with make_dds_config.sh into OUT/cyclonedds.xml for this host's processes
# (peer hosts counted as the whole swarm's processes at most).
parts_dds_config() {
  local here total
  if [ -n "$dds_config" ]; then
    base_uri="file://$(cd "$(dirname "$dds_config")" && pwd)/$(basename "$dds_config")"
    return 0
  fi
  [ -n "$interface" ] || return 0
  total=$(( (uavs + per_process - 1) / per_process + 3 + ${#faults[@]} ))
  case "$part" in
    agents) here=$(( (ids_to - ids_from + per_process) / per_process + ${#faults[@]} + 1 )) ;;
    world) here=$(( 2 + ${view:+1} + ${#faults[@]} )) ;;
    *) here=$total ;;
  esac
  bash "$root/scripts/make_dds_config.sh" --interface "$interface" --peers "$peers" --processes "$here" \
    --peer-processes "$total" --domain "$domain" --out "$out/cyclonedds.xml" 2>"$out/logs/dds-config.log" ||
    { cat "$out/logs/dds-config.log" >&2; exit 2; }
  base_uri="file://$out/cyclonedds.xml"
}

# parts_security ROLE...: the security material of this host, checked; when it was copied here from
# where it was made, its configuration fragments (which name their files by absolute path) are
# written again into OUT/security-here with this host's paths, and secure_dir points there.
parts_security() {
  local role made src=$secure_dir
  for role in "$@"; do
    [ -f "$src/$role.xml" ] && [ -f "$src/$role.pem" ] && [ -f "$src/$role.key" ] ||
      die "--secure $src: no credentials of '$role' there (copy $role.xml, $role.pem, $role.key, $role.permissions.p7s from the material)"
  done
  made=$(sed -n 's|.*<IdentityCA>file:\(.*\)/identity_ca.pem</IdentityCA>.*|\1|p' "$src/$1.xml" | head -n 1)
  [ -n "$made" ] && [ "$made" != "$src" ] || return 0
  secure_dir="$out/security-here"
  rm -rf "$secure_dir"
  mkdir -p "$secure_dir"
  for role in "$src"/*.xml; do
    grep -q "<IdentityCA>" "$role" && sed "s|file:$made/|file:$src/|g" "$role" >"$secure_dir/$(basename "$role")"
  done
}
