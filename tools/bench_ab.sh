#!/usr/bin/env bash
# Compare the paper-scene step of two benchmark binaries on a shared, noisy machine: runs them
# alternately (A B A B ...) and prints, per binary and benchmark, the minimum and the median
# time over all repetitions. Differences below the spread of one binary's runs (10-20 % here)
# mean nothing.
#   tools/bench_ab.sh old/snakesim_bench build/snakesim_bench [rounds=4] [filter=BM_PaperStep/]
# e.g. filter 'BM_PaperStep/|BM_RollingStep|BM_RubbleStep' compares the three step benchmarks.
set -euo pipefail
if [[ $# -lt 2 ]]; then
  echo "usage: $0 BENCH_A BENCH_B [ROUNDS] [FILTER]" >&2
  exit 2
fi
a=$1 b=$2 rounds=${3:-4} filter=${4:-BM_PaperStep/}
for bin in "$a" "$b"; do
  [[ -x $bin ]] || { echo "$0: not an executable: $bin" >&2; exit 2; }
done
# One run per alternative of FILTER ('A|B|C'): Google Benchmark's CSV needs the same counters
# in every benchmark of a run, and the stage-share benchmarks have more.
IFS='|' read -ra parts <<<"$filter"
for ((i = 0; i < rounds; ++i)); do
  for part in "${parts[@]}"; do
    for bin in "$a" "$b"; do
      "$bin" --benchmark_filter="$part" --benchmark_format=csv 2>/dev/null |
        awk -F, -v bin="$bin" '$1 ~ /^"BM_/ && $1 !~ /_(mean|median|stddev|cv)"$/ { gsub(/"/, "", $1); print bin, $1, $4, $5 }'
    done
  done
done | sort -k2,2 -k1,1 -k3,3g | awk '
  { k = $2 " " $1; n[k]++; v[k, n[k]] = $3; unit[k] = $4 }
  END {
    for (k in n) {
      m = n[k]; med = m % 2 ? v[k, (m + 1) / 2] : (v[k, m / 2] + v[k, m / 2 + 1]) / 2
      printf "%s: min %.3f median %.3f %s (%d runs)\n", k, v[k, 1], med, unit[k], m
    }
  }' | sort
