#!/usr/bin/env bash
# Compare the paper-scene step of two benchmark binaries on a shared, noisy machine: runs them
# alternately (A B A B ...) and prints, per binary, the minimum and the mean time per step over
# all repetitions. Differences below the spread of one binary's runs (10-20 % here) mean nothing.
#   tools/bench_ab.sh old/snakesim_bench build/snakesim_bench [rounds=4] [filter=BM_PaperStep/]
set -euo pipefail
if [[ $# -lt 2 ]]; then
  echo "usage: $0 BENCH_A BENCH_B [ROUNDS] [FILTER]" >&2
  exit 2
fi
a=$1 b=$2 rounds=${3:-4} filter=${4:-BM_PaperStep/}
for bin in "$a" "$b"; do
  [[ -x $bin ]] || { echo "$0: not an executable: $bin" >&2; exit 2; }
done
for ((i = 0; i < rounds; ++i)); do
  for bin in "$a" "$b"; do
    "$bin" --benchmark_filter="$filter" --benchmark_format=csv 2>/dev/null |
      awk -F, -v bin="$bin" '$1 ~ /^"BM_/ && $1 !~ /_(mean|median|stddev|cv)"$/ { print bin, $4, $5 }'
  done
done | awk '{ t = $2; if (!($1 in lo) || t < lo[$1]) lo[$1] = t; sum[$1] += t; n[$1]++; unit[$1] = $3 }
            END { for (k in lo) printf "%s: min %.2f mean %.2f %s (%d runs)\n", k, lo[k], sum[k] / n[k], unit[k], n[k] }'
