#!/usr/bin/env bash
# Everything CI does: install what is missing, build (Release, warnings are errors), run the whole
# suite with ctest, pytest and the installed package, and fuzz the scene parser (under ASan and
# UBSan); with SNAKESIM_SANITIZERS=1 also the whole suite under AddressSanitizer and
# UndefinedBehaviorSanitizer.
set -euo pipefail
cd "$(dirname "$0")/.."
# Each stage says when it starts and how long the script has run (CI keeps under 45 min).
stage() { echo "test.sh: [$(date +%T), ${SECONDS} s] $*"; }
stage "install what is missing"
bash tools/install_deps.sh
jobs="$(nproc)"
# ---- issue 17: every C++ file in git is laid out as .clang-format says (clang-format 14,
# Debian's package; `bash tools/check_format.sh --fix` rewrites them).
stage "layout (clang-format)"
bash tools/check_format.sh
stage "Release build"
# ---- issue 19: every option this script relies on is set here, whatever the cache holds
# (tools/quickstart.sh configures build/ with the tests off), and every ctest run goes through
# tools/ctest_checked.sh, which fails when a run executed no tests or fewer than ctest -N lists.
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DSNAKESIM_BUILD_TESTS=ON -DSNAKESIM_WERROR=ON \
      -DSNAKESIM_SANITIZE= -DSNAKESIM_BUILD_PYTHON=ON
cmake --build build -j"$jobs"
stage "Release tests"
# The Python module's tests (ctest's python.pytest) run once, by pytest itself below, so that
# its summary line is in the log; ctest runs everything else.
bash tools/ctest_checked.sh build --output-on-failure -j"$jobs" -E '^python[.]pytest$'
# ---- issue 16: the Python module (pytest's exit code 5, no tests collected, fails like any
# other), then the installed package: examples/cpp/ built against it with find_package, the
# module imported from it (tools/test_package.sh reuses build/; under a minute).
stage "Python module (pytest) and the installed package"
if [ -d build/python ]; then
  PYTHONPATH="$PWD/build/python" SNAKESIM_EXE="$PWD/build/snakesim" \
  SNAKESIM_ASSETS="$PWD/assets" /usr/bin/python3 -m pytest -p no:cacheprovider -q tests/python
else
  echo "test.sh: build/python missing: the Python module was not built" >&2
  exit 1
fi
bash tools/test_package.sh build
# ---- end of issue 16's block
# The sanitizer build and suite (SNAKESIM_SANITIZERS=1) take another ~30 min on 2 cores: with
# them CI would run ~60 min, over its 45-min budget, so CI runs them only when asked.
# SNAKESIM_SKIP_SANITIZERS=1 (the old switch) still skips them.
if [ "${SNAKESIM_SANITIZERS:-0}" = "1" ] && [ "${SNAKESIM_SKIP_SANITIZERS:-0}" != "1" ]; then
  stage "AddressSanitizer + UndefinedBehaviorSanitizer build"
  # -O1 -g1 (line tables): enough for the sanitizers' reports (file:line stacks), and faster to
  # compile than RelWithDebInfo's -O2 -g (full debug information).
  cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSNAKESIM_SANITIZE=address,undefined \
        -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
        -DSNAKESIM_BUILD_TESTS=ON -DSNAKESIM_WERROR=ON -DSNAKESIM_BUILD_BENCH=OFF \
        -DSNAKESIM_BUILD_PYTHON=OFF
  cmake --build build-asan -j"$jobs"
  stage "sanitizer tests"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
  LSAN_OPTIONS="suppressions=$PWD/tools/lsan.supp" \
    bash tools/ctest_checked.sh build-asan --output-on-failure -j"$jobs"
fi
# ---- end of issue 19's block
# Fuzz the scene parser for a bounded time (SNAKESIM_FUZZ_SECONDS, default 60; the build takes
# ~1 min more), keeping CI under ~25 min. SNAKESIM_SKIP_FUZZ=1 skips it; tools/fuzz.sh skips
# itself with a message when clang with libFuzzer cannot be installed.
if [ "${SNAKESIM_SKIP_FUZZ:-0}" != "1" ]; then
  stage "fuzzing the scene parser"
  bash tools/fuzz.sh
fi
stage "all passed"
