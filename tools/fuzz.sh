#!/usr/bin/env bash
# Fuzzes the scene parser: builds fuzz/scene_fuzzer.cpp with clang++ and libFuzzer (plus
# AddressSanitizer and UndefinedBehaviorSanitizer) directly against scene/scene.cpp and scene/mesh.cpp,
# seeds the corpus from assets/scenes/*.json and runs for a bounded time.
#   SNAKESIM_FUZZ_SECONDS  total fuzzing time (default 60)
#   SNAKESIM_FUZZ_DIR      work folder: binary, corpus, crash files (default build-fuzz)
# Exits 0 when clang or libFuzzer cannot be had (says so), 1 when the fuzzer finds a problem.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${SNAKESIM_FUZZ_SECONDS:-60}"
work="${SNAKESIM_FUZZ_DIR:-build-fuzz}"
mkdir -p "$work"

find_clang() {
  for c in clang++ clang++-14 clang++-15 clang++-16; do
    if command -v "$c" >/dev/null 2>&1; then echo "$c"; return 0; fi
  done
  return 1
}
# Does this clang link a libFuzzer target with the sanitizers?
can_fuzz() {
  printf 'extern "C" int LLVMFuzzerTestOneInput(const unsigned char*, unsigned long) { return 0; }\n' \
    > "$work/probe.cpp"
  "$1" -fsanitize=fuzzer,address,undefined "$work/probe.cpp" -o "$work/probe" >/dev/null 2>&1
}

CXX="$(find_clang || true)"
if [ -z "$CXX" ] || ! can_fuzz "$CXX"; then
  echo "fuzz: clang++ with libFuzzer missing; installing clang and libclang-rt-14-dev"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  if { $SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive \
       $SUDO apt-get install -y -qq --no-install-recommends clang libclang-rt-14-dev; } >/dev/null 2>&1; then
    CXX="$(find_clang || true)"
  fi
  if [ -z "$CXX" ] || ! can_fuzz "$CXX"; then
    echo "fuzz: SKIPPED: clang++ with -fsanitize=fuzzer is not available on this machine"
    exit 0
  fi
fi

echo "fuzz: building $work/scene_fuzzer with $CXX"
# The scene loader reaches into overrides, obstacle fields, terrain, limits, gait tables and
# the engine's model set-up: every source of io/ (or of the folders split from it), engine/ and analytic geometry/
# (FCL stays out: it is only in geometry/fcl_*.cpp). The mesh reader is linked as it is
# (scene/mesh.cpp with assimp), not through the command line's plugin (scene/mesh_lazy.cpp,
# scene/mesh_plugin.cpp).
sources="$(ls base/*.cpp scene/*.cpp output/*.cpp sweep/*.cpp figures/*.cpp engine/*.cpp geometry/*.cpp | grep -v -e '^geometry/fcl_' -e '^scene/mesh_lazy[.]cpp$' -e '^scene/mesh_plugin[.]cpp$') fuzz/scene_fuzzer.cpp"
flags="-std=c++20 -O1 -gline-tables-only -fno-omit-frame-pointer \
  -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -I. \
  -isystem /usr/include/eigen3"
# One object per source, on every core (a single clang call compiles them one after another).
rm -rf "$work/obj"
mkdir -p "$work/obj"
export CXX flags work
printf '%s\n' $sources | xargs -P "$(nproc)" -I{} sh -c \
  '$CXX $flags -c "{}" -o "$work/obj/$(echo "{}" | tr / _).o" || exit 255'
"$CXX" -fsanitize=fuzzer,address,undefined "$work"/obj/*.o -lassimp -pthread -o "$work/scene_fuzzer"

# The corpus lives on between runs; the shipped scenes seed it every time.
mkdir -p "$work/corpus" "$work/artifacts" "$work/empty_base"
cp assets/scenes/*.json "$work/corpus/"
echo "fuzz: running for ${seconds} s (corpus $work/corpus, crashes in $work/artifacts)"
SNAKESIM_FUZZ_BASE="$PWD/$work/empty_base" \
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
  "$work/scene_fuzzer" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -max_len=8192 -dict=fuzz/scene.dict -print_final_stats=1 \
    -artifact_prefix="$work/artifacts/" "$work/corpus" 2>"$work/fuzz.log" || {
  status=$?
  tail -n 60 "$work/fuzz.log"
  echo "fuzz: FAILED (exit $status): reproduce with $work/scene_fuzzer $work/artifacts/<file>"
  exit 1
}
grep -E '^(#[0-9]+.*DONE|stat::number_of_executed_units|stat::peak_rss_mb)' "$work/fuzz.log" || true
echo "fuzz: no crash in ${seconds} s"
