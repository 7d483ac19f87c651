#!/usr/bin/env bash
# Builds the swarmnet image from a built tree, without pulling anything: the programs (world, planner,
# agent, view), exactly the shared libraries they load (found with ldd, with the dynamic loader and the Cyclone DDS
# plug-ins), the scenarios and the container Cyclone configuration, copied onto an empty base
# (FROM scratch). A user with a registry may pass --build-arg BASE=debian:12-slim (or any image);
# the programs run through their own loader and libraries either way.
#
#   docker/build.sh [BUILD_DIR] [--tag TAG] [--no-build] [--no-env] [docker build options, e.g. --build-arg BASE=...]
#
# BUILD_DIR defaults to build/; the tree is configured and built there first (incrementally; as
# scripts/run_swarm.sh does) unless --no-build is given. The image is TAG (default swarmnet:local).
# Also writes docker/.env (unless --no-env) so that `docker-compose -f docker/compose.yaml up` runs
# the containers as the user who built the image (the report then belongs to that user), and makes
# the default output folder runs/docker.
set -euo pipefail

usage() {
  awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"
}

here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/.." && pwd)
build="" tag=swarmnet:local write_env=1 no_build=0 docker_args=()
if [ $# -gt 0 ] && [ "${1#-}" = "$1" ]; then
  build=$1 # BUILD_DIR comes first, or not at all
  shift
fi
while [ $# -gt 0 ]; do
  case "$1" in
    --tag) tag=${2:?--tag needs a name}; shift 2 ;;
    --no-env) write_env=0; shift ;;
    --no-build) no_build=1; shift ;;
    -h|--help) usage; exit 0 ;;
    *) docker_args+=("$1"); shift ;; # for docker build
  esac
done
build=${build:-$root/build}
if [ "$no_build" -eq 0 ]; then
  # shellcheck source=../scripts/lib.sh
  source "$root/scripts/lib.sh"
  echo "build.sh: building the tree in $build"
  swarmnet_build "$build" || { echo "build.sh: error: the build failed" >&2; exit 2; }
fi
bin="$build/bin"
programs=(swarm-world swarm-planner swarm-agent swarm-view)
for p in "${programs[@]}"; do
  [ -x "$bin/$p" ] || { echo "build.sh: error: $bin/$p is missing (build the tree first, or drop --no-build)" >&2; exit 2; }
done
command -v ldd >/dev/null || { echo "build.sh: error: ldd is needed" >&2; exit 2; }
command -v docker >/dev/null || { echo "build.sh: error: docker is not installed" >&2; exit 2; }

stage=$(mktemp -d "${TMPDIR:-/tmp}/swarmnet-image.XXXXXX")
trap 'rm -rf "$stage"' EXIT
ctx="$stage/context"
fs="$ctx/rootfs"
opt="$fs/opt/swarmnet"
mkdir -p "$opt/bin" "$opt/lib" "$opt/etc" "$opt/scenarios" "$fs/tmp"
chmod 1777 "$fs/tmp"

# ldd_deps FILE: the absolute paths of the shared libraries FILE loads (the loader included).
ldd_deps() {
  ldd "$1" | awk -v file="$1" '
    $2 == "=>" && $3 ~ /^\// { print $3; next }
    $2 == "=>" && $3 == "not" { print "build.sh: error: " file ": " $1 " not found" > "/dev/stderr"; bad = 1; next }
    $1 ~ /^\// { print $1 }
    END { exit bad }'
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
  deps=$(ldd_deps "$bin/$p") || { echo "build.sh: error: $bin/$p needs a library this machine does not have" >&2; exit 2; }
  cp -L "$bin/$p" "$opt/bin/$p"
  # debug information is most of a RelWithDebInfo program; the symbols stay (backtraces)
  if command -v strip >/dev/null; then strip --strip-debug "$opt/bin/$p"; fi
  for lib in $deps; do add_lib "$lib"; done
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
      deps=$(ldd_deps "$plugin") || { echo "build.sh: error: $plugin needs a library this machine does not have" >&2; exit 2; }
      for lib in $deps; do add_lib "$lib"; done
    done
  done
fi

cp "$root"/scenarios/*.yaml "$opt/scenarios/"
cp "$here/cyclonedds-container.xml" "$opt/etc/cyclonedds.xml"
cp "$here/Dockerfile" "$ctx/Dockerfile"
# The loader's file name depends on the architecture; the image runs it as /opt/swarmnet/lib/ld.so.
cp -L "$opt/lib/$loader" "$opt/lib/ld.so"

# No registry: never pull. The legacy builder pulls nothing for FROM scratch; BuildKit (when the
# buildx plug-in is there) neither, as the Dockerfile has no syntax directive.
if ! docker buildx version >/dev/null 2>&1; then
  export DOCKER_BUILDKIT=0
fi
echo "build.sh: $(ls "$opt/lib" | wc -l) libraries, $(du -sh "$fs" | cut -f1) in all; building $tag"
if ! docker build --quiet -t "$tag" "${docker_args[@]}" "$ctx" >"$stage/build.log" 2>&1; then
  cat "$stage/build.log" >&2
  echo "build.sh: error: docker build failed" >&2
  exit 1
fi
echo "build.sh: image $tag built ($(docker image inspect -f '{{.Size}}' "$tag" | awk '{printf "%.1f MB", $1 / 1e6}'))"

if [ "$write_env" -eq 1 ]; then
  uid=${SUDO_UID:-$(id -u)} gid=${SUDO_GID:-$(id -g)}
  printf '# written by docker/build.sh: compose runs the containers as the user who built the image\nSWARM_UID=%s\nSWARM_GID=%s\nSWARM_IMAGE=%s\n' \
    "$uid" "$gid" "$tag" >"$here/.env"
  # The default output folder, made now and owned by that user (docker would make it root's).
  for d in "$root/runs" "$root/runs/docker"; do
    if [ ! -d "$d" ]; then
      mkdir "$d"
      [ "$(id -u)" -ne 0 ] || chown "$uid:$gid" "$d"
    fi
  done
  echo "build.sh: wrote docker/.env (containers run as $uid:$gid); output folder runs/docker"
fi
