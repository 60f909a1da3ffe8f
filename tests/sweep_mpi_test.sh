#!/usr/bin/env bash
# ctest SweepMpi.SameBytesAsThreads: a small sweep with -j 1, -j 2 and under
# `mpirun --oversubscribe -np 3` must give the same results.csv and summary.csv bytes.
# Usage: sweep_mpi_test.sh SNAKESIM SWEEP.json HAVE_MPI(ON|OFF). Exit 77 (skipped) when mpirun
# is absent, or when the binary has no MPI (after checking that it says so under mpirun).
set -euo pipefail
exe="$1"; sweep="$2"; have_mpi="${3:-OFF}"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# Open MPI's own allocations are not ours to leak-check (ASan build).
export ASAN_OPTIONS="${ASAN_OPTIONS:-}:detect_leaks=0"
# Open MPI's memory patcher hooks the allocator, which the ASan build intercepts too; the
# sweep needs no registration cache.
export OMPI_MCA_memory="^patcher"
# The sweep has invalid cases on purpose: every row is written and it exits 3 (issue 25).
exit3() { local code=0; "$@" || code=$?; [ "$code" -eq 3 ] || { echo "exit $code, expected 3: $*"; exit 1; }; }
exit3 "$exe" sweep "$sweep" --out "$tmp/j1" -j 1 --quiet
exit3 "$exe" sweep "$sweep" --out "$tmp/j2" -j 2 --quiet
cmp "$tmp/j1/results.csv" "$tmp/j2/results.csv"
cmp "$tmp/j1/summary.csv" "$tmp/j2/summary.csv"
grep -q ',invalid,invalid_scene,' "$tmp/j1/results.csv"
if ! command -v mpirun >/dev/null 2>&1; then
  echo "SKIP: mpirun not found (install openmpi-bin); -j 1 and -j 2 gave the same bytes"
  exit 77
fi
if [ "$have_mpi" != "ON" ] && [ "$have_mpi" != "1" ] && [ "$have_mpi" != "TRUE" ]; then
  set +e
  mpirun --oversubscribe -np 2 "$exe" sweep "$sweep" --out "$tmp/nompi" --quiet 2>"$tmp/err"
  code=$?
  set -e
  cat "$tmp/err"
  [ "$code" -ne 0 ] && grep -q "built without MPI" "$tmp/err"
  echo "SKIP: snakesim built without MPI (it says so under mpirun)"
  exit 77
fi
exit3 mpirun --oversubscribe -np 3 "$exe" sweep "$sweep" --out "$tmp/np3" --quiet
cmp "$tmp/j1/results.csv" "$tmp/np3/results.csv"
cmp "$tmp/j1/summary.csv" "$tmp/np3/summary.csv"
# which rank ran what (informative: on a loaded machine one rank may finish all before another starts)
awk -F, 'NR > 1 { n[$4]++ } END { for (r in n) printf "rank %s ran %d runs\n", r, n[r] }' "$tmp/np3/timing.csv"
echo "results.csv and summary.csv: same bytes for -j 1, -j 2 and mpirun -np 3"
