#!/usr/bin/env bash
# Bytes check for refactors that must not change outputs: runs every asset scene (short
# durations, every output) and a small sweep with two builds of snakesim and compares every
# file, summary.json without its timing and version fields.
#   tools/bytes_check.sh OLD_BINARY NEW_BINARY [WORK_DIR]
# Exit 0 when every output is the same bytes, 1 (listing the differences) otherwise.
set -euo pipefail
old=$1
new=$2
work=${3:-$(mktemp -d)}
root=$(cd "$(dirname "$0")/.." && pwd)
scenes=(paper:3 rolling:1 rubble:0.5 dense_field:1 step:1 slope:1 scales:1 sidewinding:1
  tapered:1 open_ground:1 anisotropic_open_ground:1 reference_gait:1)
status=0
# A mesh obstacle (no asset scene has one): the paper scene with its second cylinder replaced by
# the hex prism, which the snake touches in the first 3 s.
mesh="obstacles.1={\"shape\":\"mesh\",\"file\":\"$root/assets/meshes/hex_prism.obj\",\"center\":[-0.4,0.35]}"
scenes+=(paper_mesh:3)
strip() { grep -v -E '"(step_microseconds|wall_seconds|version|command_line)"' "$1"; }
for entry in "${scenes[@]}"; do
  name=${entry%%:*}
  dur=${entry##*:}
  file=$name extra=()
  [[ $name == paper_mesh ]] && file=paper extra=(--set "$mesh")
  for which in old new; do
    bin=$old
    [[ $which == new ]] && bin=$new
    rm -rf "$work/$which/$name"
    "$bin" run "$root/assets/scenes/$file.json" --out "$work/$which/$name" --duration "$dur" \
      --outputs all --quiet "${extra[@]}" || echo "$which $name: exit $?"
  done
  for f in "$work/old/$name"/*; do
    b=$(basename "$f")
    if [[ $b == summary.json ]]; then
      if ! cmp -s <(strip "$f") <(strip "$work/new/$name/$b"); then
        echo "DIFFERS: $name/$b"
        status=1
      fi
    elif ! cmp -s "$f" "$work/new/$name/$b"; then
      echo "DIFFERS: $name/$b"
      status=1
    fi
  done
done
spec="$root/assets/sweeps/paper_spacing.json"
for which in old new; do
  bin=$old
  [[ $which == new ]] && bin=$new
  rm -rf "$work/$which/sweep"
  "$bin" sweep "$spec" --out "$work/$which/sweep" --set simulation.duration=0.3 -j 2 --quiet >/dev/null ||
    echo "$which sweep: exit $?"
done
for f in summary.csv results.csv; do
  if ! cmp -s "$work/old/sweep/$f" "$work/new/sweep/$f"; then
    echo "DIFFERS: sweep/$f"
    status=1
  fi
done
[[ $status == 0 ]] && echo "bytes check: every output the same ($work)"
exit $status
