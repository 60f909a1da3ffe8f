#!/usr/bin/env bash
# The fidelity criterion of a change that moves the paper scene's trajectory (issue 29): runs
# assets/scenes/paper.json for 4 s with two builds and prints the largest distance between their
# CG paths (x_cg, y_cg, z_cg of trajectory.csv, every sample) [m].
#   tools/cg_compare.sh OLD_BINARY NEW_BINARY [SCENE] [DURATION]
# Exit 0 when that distance is below 1 mm, 1 otherwise, 2 when a run fails (its exit code is
# printed: a run that stops early would otherwise compare a shorter path).
set -euo pipefail
old=$1
new=$2
root=$(cd "$(dirname "$0")/.." && pwd)
scene=${3:-$root/assets/scenes/paper.json}
dur=${4:-4}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for which in old new; do
  bin=$old
  [[ $which == new ]] && bin=$new
  rc=0
  "$bin" run "$scene" --out "$work/$which" --duration "$dur" --quiet >/dev/null || rc=$?
  if [[ $rc -ne 0 ]]; then
    echo "$0: $bin run $scene exited $rc (no comparison)" >&2
    exit 2
  fi
done
paste -d, "$work/old/trajectory.csv" "$work/new/trajectory.csv" | awk -F, -v half=0 -v at=- '
  NR == 1 { half = NF / 2; for (c = 1; c <= half; ++c) col[$c] = c; next }
  { dx = $(col["x_cg"]) - $(half + col["x_cg"]); dy = $(col["y_cg"]) - $(half + col["y_cg"]);
    dz = $(col["z_cg"]) - $(half + col["z_cg"]); d = sqrt(dx * dx + dy * dy + dz * dz);
    if (d > worst) { worst = d; at = $1 } }
  END { printf "largest CG distance over %s s: %.3g m (t = %s)\n", $1, worst, at; exit worst < 1e-3 ? 0 : 1 }'
