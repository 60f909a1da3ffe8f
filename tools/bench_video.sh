#!/usr/bin/env bash
# What --video costs over --frames: runs `snakesim run SCENE --duration 5` alternately with
# --frames and with --video (F V F V ...), each ROUNDS times, and prints per variant the
# minimum and mean wall time, the mean CPU time (user + sys, ffmpeg included: /usr/bin/time
# counts waited-for children) and the ratio of the mean wall times video / frames.
#   tools/bench_video.sh [SNAKESIM=build/snakesim] [ROUNDS=4] [SCENE=assets/scenes/paper.json]
set -euo pipefail
exe=${1:-build/snakesim} rounds=${2:-4} scene=${3:-assets/scenes/paper.json}
[[ -x $exe ]] || { echo "$0: not an executable: $exe" >&2; exit 2; }
command -v ffmpeg > /dev/null || { echo "$0: ffmpeg is not installed" >&2; exit 2; }
[[ -x /usr/bin/time ]] || { echo "$0: /usr/bin/time is missing (Debian package time)" >&2; exit 2; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for ((i = 0; i < rounds; ++i)); do
  for mode in frames video; do
    /usr/bin/time -f "$mode %e %U %S" -o "$out/time" \
      "$exe" run "$scene" --duration 5 --"$mode" --quiet --out "$out/$mode" > /dev/null
    cat "$out/time"
  done
done | awk '{ w[$1] += $2; c[$1] += $3 + $4; n[$1]++; if (!($1 in lo) || $2 < lo[$1]) lo[$1] = $2 }
            END { for (k in w) printf "%-6s wall min %.2f mean %.2f s, CPU mean %.2f s (%d runs)\n",
                                 k, lo[k], w[k] / n[k], c[k] / n[k], n[k]
                  printf "video / frames: wall %.3f (means), CPU %.3f\n",
                         (w["video"] / n["video"]) / (w["frames"] / n["frames"]),
                         (c["video"] / n["video"]) / (c["frames"] / n["frames"]) }'
