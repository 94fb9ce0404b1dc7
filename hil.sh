#!/usr/bin/env bash
# heli-hil set-up and entry point: installs missing Debian packages (as root), configures the
# Release preset, builds incrementally, then runs what was asked.
#
#   ./hil.sh run SCENARIO [heli-hil run options]   run a scenario end to end
#   ./hil.sh test [ctest options]                  the whole test suite (but the long tier: -L long)
#   ./hil.sh sanitize [ctest options]              the unit tier built with ASan and UBSan
#   ./hil.sh bench [benchmark options]             the microbenchmarks (heli-bench)
set -euo pipefail
cd "$(dirname "$0")"

usage() { sed -n '2,8p' "$(basename "$0")" | sed 's/^# \{0,1\}//'; }

ensure_packages() {
  local missing=()
  while read -r pkg; do
    [[ -z "$pkg" || "$pkg" == \#* ]] && continue
    dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || missing+=("$pkg")
  done < debian-packages.txt
  ((${#missing[@]} == 0)) && return 0
  if [[ $(id -u) -ne 0 ]]; then
    echo "hil.sh: missing Debian packages. Install them with:" >&2
    echo "  sudo apt-get update && sudo apt-get install -y --no-install-recommends ${missing[*]}" >&2
    exit 2
  fi
  echo "hil.sh: installing ${missing[*]}" >&2
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
}

# build PRESET [TARGET...]: everything, or only the targets named (a run needs the two
# programs, not the tests).
build() {
  local preset=$1
  shift
  [[ -f build/$preset/build.ninja ]] || cmake --preset "$preset" >&2
  cmake --build --preset "$preset" -j "$(nproc)" ${1:+--target "$@"} >&2
}

case "${1:-}" in
  run)
    shift
    ensure_packages && build release heli-hil heli-hil-onboard
    exec build/release/heli-hil run "$@"
    ;;
  test)
    shift
    ensure_packages && build release
    # Without options: every tier but the long one (the fuzzer's 10^6 inputs).
    (($# > 0)) || set -- -LE long
    exec ctest --preset release -j "$(nproc)" "$@"
    ;;
  sanitize)
    shift
    ensure_packages && build sanitize
    exec ctest --preset sanitize -j "$(nproc)" "$@"
    ;;
  bench)
    shift
    ensure_packages && build release heli-bench
    exec build/release/bench/heli-bench "$@"
    ;;
  *)
    usage
    exit 2
    ;;
esac
