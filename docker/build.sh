#!/usr/bin/env bash
# Builds the swarmnet image from a built tree, without pulling anything: the three programs, exactly
# the shared libraries they load (found with ldd, with the dynamic loader and the Cyclone DDS
# plug-ins), the scenarios and the container Cyclone configuration, copied onto an empty base
# (FROM scratch). A user with a registry may pass --build-arg BASE=debian:12-slim (or any image);
# the programs run through their own loader and libraries either way.
#
#   docker/build.sh BUILD_DIR [--tag TAG] [--no-env] [docker build options, e.g. --build-arg BASE=...]
#
# Also writes docker/.env (unless --no-env) so that `docker-compose -f docker/compose.yaml up` runs
# the containers as the user who built the image (the report then belongs to that user), and makes
# the default output folder runs/docker.
set -euo pipefail

usage() {
  sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'
}

here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/.." && pwd)
build="" tag=swarmnet:local write_env=1 docker_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --tag) tag=${2:?--tag needs a name}; shift 2 ;;
    --no-env) write_env=0; shift ;;
    -h|--help) usage; exit 0 ;;
    *) if [ -z "$build" ] && [ "${1#-}" = "$1" ]; then build=$1; else docker_args+=("$1"); fi; shift ;;
  esac
done
[ -n "$build" ] || { echo "build.sh: error: no build tree given" >&2; usage >&2; exit 2; }
bin="$build/bin"
programs=(swarm-world swarm-planner swarm-agent)
for p in "${programs[@]}"; do
  [ -x "$bin/$p" ] || { echo "build.sh: error: $bin/$p is missing (build the tree first)" >&2; exit 2; }
done
command -v ldd >/dev/null || { echo "build.sh: error: ldd is needed" >&2; exit 2; }
command -v docker >/dev/null || { echo "build.sh: error: docker is not installed" >&2; exit 2; }

stage=$(mktemp -d "${TMPDIR:-/tmp}/swarmnet-image.XXXXXX")
trap 'rm -rf "$stage"' EXIT
fs="$stage/rootfs"
opt="$fs/opt/swarmnet"
mkdir -p "$opt/bin" "$opt/lib" "$opt/etc" "$opt/scenarios" "$fs/tmp"
chmod 1777 "$fs/tmp"

# ldd_deps FILE: the absolute paths of the shared libraries FILE loads (the loader included).
ldd_deps() {
  ldd "$1" | awk '
    $2 == "=>" && $3 ~ /^\// { print $3; next }
    $2 == "=>" && $3 == "not" { print "MISSING " $1 > "/dev/stderr"; exit 1 }
    $1 ~ /^\// { print $1 }'
}

declare -A seen=()
loader=""
add_lib() { # add_lib PATH: copies PATH (resolved) into /opt/swarmnet/lib under its ldd name
  local path=$1 name
  name=$(basename "$path")
  [ -n "${seen[$name]:-}" ] && return 0
  seen[$name]=1
  cp -L "$path" "$opt/lib/$name"
  case "$name" in ld-linux*.so*|ld64.so*|ld-musl*) loader=$name ;; esac
}

for p in "${programs[@]}"; do
  cp -L "$bin/$p" "$opt/bin/$p"
  # debug information is most of a RelWithDebInfo program; the symbols stay (backtraces)
  if command -v strip >/dev/null; then strip --strip-debug "$opt/bin/$p"; fi
  while read -r lib; do add_lib "$lib"; done < <(ldd_deps "$bin/$p")
done
[ -n "$loader" ] || { echo "build.sh: error: ldd named no dynamic loader for the programs" >&2; exit 2; }

# Cyclone DDS loads its security plug-ins (only when DDS Security is configured) by dlopen from a
# directory compiled into libddsc: the Debian package's libddsc0debian folder, or the library's own.
ddsc=$(ldd "$bin/swarm-world" | awk '$1 ~ /^libddsc/ { print $3 }')
if [ -n "$ddsc" ]; then
  ddsc_dir=$(dirname "$(readlink -f "$ddsc")")
  for d in "$ddsc_dir/libddsc0debian" "$ddsc_dir"; do
    for plugin in "$d"/libdds_security_*.so; do
      [ -f "$plugin" ] || continue
      mkdir -p "$fs$d"
      cp -L "$plugin" "$fs$plugin"
      while read -r lib; do add_lib "$lib"; done < <(ldd_deps "$plugin")
    done
  done
fi

cp "$root"/scenarios/*.yaml "$opt/scenarios/"
cp "$here/cyclonedds-container.xml" "$opt/etc/cyclonedds.xml"
cp "$here/Dockerfile" "$stage/Dockerfile"
# The loader's file name depends on the architecture; the image runs it as /opt/swarmnet/lib/ld.so.
cp -L "$opt/lib/$loader" "$opt/lib/ld.so"

# No registry: never pull. The legacy builder pulls nothing for FROM scratch; BuildKit (when the
# buildx plug-in is there) neither, as the Dockerfile has no syntax directive.
if ! docker buildx version >/dev/null 2>&1; then
  export DOCKER_BUILDKIT=0
fi
echo "build.sh: $(ls "$opt/lib" | wc -l) libraries, $(du -sh "$fs" | cut -f1) in all; building $tag"
docker build --quiet -t "$tag" "${docker_args[@]}" "$stage" >/dev/null
echo "build.sh: image $tag built"

if [ "$write_env" -eq 1 ]; then
  uid=${SUDO_UID:-$(id -u)} gid=${SUDO_GID:-$(id -g)}
  printf '# written by docker/build.sh: compose runs the containers as the user who built the image\nSWARM_UID=%s\nSWARM_GID=%s\nSWARM_IMAGE=%s\n' \
    "$uid" "$gid" "$tag" >"$here/.env"
  if [ ! -d "$root/runs/docker" ]; then
    mkdir -p "$root/runs/docker"
    [ "$(id -u)" -ne 0 ] || chown "$uid:$gid" "$root/runs/docker"
  fi
fi
