#!/usr/bin/env bash
# The installed package as a user sees it: cmake --install the Release tree into a fresh prefix,
# build examples/cpp/ from a separate folder with find_package(snakesim CONFIG REQUIRED) and
# run both programs, then import the installed Python module (when it was built) and run
# examples/python/amplitude_study.py from the prefix. Any failure fails the script.
#   tools/test_package.sh [BUILD_DIR=build]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
work=$(mktemp -d "${TMPDIR:-/tmp}/snakesim_package.XXXXXX")
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix
cmake --install "$build" --prefix "$prefix" > "$work/install.log"
echo "test_package: installed into $prefix ($(find "$prefix" -type f | wc -l) files):"
( cd "$prefix" && find . -maxdepth 3 -not -path './include/snakesim/*/*' | sort | sed 's/^/  /' )
for f in lib/cmake/snakesim/snakesimConfig.cmake lib/cmake/snakesim/snakesimConfigVersion.cmake \
         include/snakesim/snakesim.hpp include/snakesim/sim/simulation.hpp bin/snakesim; do
  [[ -e $prefix/$f ]] || { echo "test_package: missing $f" >&2; exit 1; }
done
# Only the public headers and the source headers they include: no internals of the renderer,
# the figures, the solver's dense LU or the command line.
for f in include/snakesim/io/plot_common.hpp include/snakesim/render/osmesa_impl.hpp \
         include/snakesim/engine/dense_lu.hpp include/snakesim/apps; do
  [[ ! -e $prefix/$f ]] || { echo "test_package: $f is installed, but it is internal" >&2; exit 1; }
done
for f in snakesim scene simulation controller state result; do
  [[ -e $prefix/include/snakesim/$f.hpp ]] || { echo "test_package: missing public $f.hpp" >&2; exit 1; }
done
echo "test_package: $(find "$prefix/include" -name '*.hpp' | wc -l) headers installed"

# The examples, configured with nothing but the prefix.
cmake -S examples/cpp -B "$work/examples" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release \
  > "$work/examples-configure.log" || { cat "$work/examples-configure.log"; exit 1; }
grep "snakesim " "$work/examples-configure.log" || true
cmake --build "$work/examples" -j"$(nproc)" > "$work/examples-build.log" \
  || { cat "$work/examples-build.log"; exit 1; }
scenes=$prefix/share/snakesim/scenes
echo "test_package: step_scene paper.json 2 s"
"$work/examples/step_scene" "$scenes/paper.json" 2 | tail -3
echo "test_package: own_controller open_ground.json 10 s"
"$work/examples/own_controller" "$scenes/open_ground.json" 10 0 1 | tail -2
"$prefix/bin/snakesim" validate "$scenes/paper.json"

pydir=$(find "$prefix" -name 'snakesim.cpython-*.so' -printf '%h\n' | head -1)
if [[ -n $pydir ]]; then
  echo "test_package: Python module from $pydir"
  ( cd "$work" && PYTHONPATH=$pydir /usr/bin/python3 -c \
      "import snakesim, sys; assert snakesim.__file__.startswith(sys.argv[1]), snakesim.__file__; print('  import snakesim', snakesim.__version__, 'from', snakesim.__file__)" "$prefix" )
  PYTHONPATH=$pydir /usr/bin/python3 examples/python/amplitude_study.py --scene "$scenes/paper.json" \
    --duration 2 --amplitudes 20,30,40 --plot "$work/amplitude_study.png"
else
  echo "test_package: no Python module in the install (not built)"
fi
echo "test_package: ok"
