#!/usr/bin/env bash
# Whole-process start-up of the command line, timed from outside (subprocesses): `snakesim
# --help`, `validate paper.json` and a one-step `run` (--duration = dt, --quiet, no outputs but
# the summary), each N times, in turn; prints the minimum and the median wall time per command
# [ms], plus the shared objects a command loads (LD_DEBUG=statistics is not needed: ldd and
# /proc are deterministic). Wall times on a loaded machine are noisy: compare minima, and two
# binaries alternately (give several).
#   tools/bench_startup.sh [SNAKESIM=build/snakesim ...] [-n N=50]
set -euo pipefail
cd "$(dirname "$0")/.."
n=50
bins=()
while [[ $# -gt 0 ]]; do
  case $1 in
    -n) n=$2; shift 2 ;;
    *) bins+=("$1"); shift ;;
  esac
done
[[ ${#bins[@]} -gt 0 ]] || bins=(build/snakesim)
for b in "${bins[@]}"; do [[ -x $b ]] || { echo "$0: not an executable: $b" >&2; exit 2; }; done
scene=assets/scenes/paper.json
work=$(mktemp -d "${TMPDIR:-/tmp}/snakesim_startup.XXXXXX")
trap 'rm -rf "$work"' EXIT
commands=("--help" "validate $scene" "run $scene --out $work/one --duration 0.001 --quiet --outputs trajectory")
now_ns() { date +%s%N; }
declare -A times
for ((i = 0; i < n; ++i)); do
  for b in "${bins[@]}"; do
    for c in "${commands[@]}"; do
      # shellcheck disable=SC2086
      t0=$(now_ns); "$b" $c > /dev/null 2>&1 || { echo "$0: failed: $b $c" >&2; exit 1; }; t1=$(now_ns)
      times["$b|$c"]+="$(((t1 - t0) / 1000)) "
    done
  done
done
for b in "${bins[@]}"; do
  echo "$b: $(ldd "$b" | wc -l) shared objects (ldd)"
  for c in "${commands[@]}"; do
    printf '%s\n' ${times["$b|$c"]} | sort -n |
      awk -v c="${c%% --out*}" '{ v[NR] = $1 } END { printf "  %-28s min %6.1f ms  median %6.1f ms  (%d runs)\n", c, v[1] / 1000, v[int((NR + 1) / 2)] / 1000, NR }'
  done
done
