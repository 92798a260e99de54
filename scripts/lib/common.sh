# Shared by scripts/demo, scripts/test and the other scripts: install missing Debian packages,
# configure with CMake + Ninja into build/, build. Source it; do not run it.
set -euo pipefail

ARBITER_ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
ARBITER_BUILD=${ARBITER_BUILD:-$ARBITER_ROOT/build}

log() { printf '\033[1m[arbiter]\033[0m %s\n' "$*" >&2; }

# Installs the packages of scripts/debian-packages.txt that dpkg does not report installed.
ensure_packages() {
  local wanted=() missing=() pkg
  mapfile -t wanted < <(grep -v '^\s*#' "$ARBITER_ROOT/scripts/debian-packages.txt" | sed '/^\s*$/d')
  for pkg in "${wanted[@]}"; do
    dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q 'install ok installed' || missing+=("$pkg")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  log "installing Debian packages: ${missing[*]}"
  local sudo=()
  [ "$(id -u)" -ne 0 ] && sudo=(sudo)
  "${sudo[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

configure() {
  if [ ! -f "$ARBITER_BUILD/build.ninja" ]; then
    log "configuring into $ARBITER_BUILD"
    cmake -S "$ARBITER_ROOT" -B "$ARBITER_BUILD" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DARBITER_WARNINGS_AS_ERRORS=ON "$@"
  fi
}

# Builds the given targets (all when none). Two cores: ninja's default of cores + 2 jobs would
# swap on the CGAL files, so cap the parallelism at the number of cores.
build() {
  log "building ${*:-all}"
  cmake --build "$ARBITER_BUILD" --parallel "$(nproc)" ${1:+--target "$@"}
}
