#!/usr/bin/env bash
# The installed package as a user sees it, twice: (1) cmake --install the Release tree into a
# fresh prefix; (2) cpack -G DEB, the .deb extracted with dpkg-deb -x into a temporary root (not
# installed with dpkg/apt: this machine is shared, and a system-wide snakesim would shadow the
# others' builds). For each tree: build examples/cpp/ from a separate folder with
# find_package(snakesim CONFIG REQUIRED) and run both programs, then import the installed
# Python module (the .deb's from its /usr/lib/python3/dist-packages) and run the Python
# examples from that tree. Any failure fails the script.
#   tools/test_package.sh [BUILD_DIR=build] [--no-deb]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
[[ $build == --no-deb ]] && build=build
no_deb=0
for a in "$@"; do [[ $a == --no-deb ]] && no_deb=1; done
work=$(mktemp -d "${TMPDIR:-/tmp}/snakesim_package.XXXXXX")
trap 'rm -rf "$work"' EXIT

# test_tree ROOT NAME: the checks of one installed tree (ROOT is its prefix: P, or DEBROOT/usr).
test_tree() {
  local prefix=$1 name=$2
  echo "test_package[$name]: $prefix ($(find "$prefix" -type f | wc -l) files):"
  ( cd "$prefix" && find . -maxdepth 3 -not -path './include/snakesim/*/*' | sort | sed 's/^/  /' )
  for f in include/snakesim/snakesim.hpp include/snakesim/simulation.hpp bin/snakesim; do
    [[ -e $prefix/$f ]] || { echo "test_package[$name]: missing $f" >&2; exit 1; }
  done
  [[ -n $(find "$prefix" -path '*/cmake/snakesim/snakesimConfig.cmake') ]] \
    || { echo "test_package[$name]: missing lib/.../cmake/snakesim/snakesimConfig.cmake" >&2; exit 1; }
  # Only the public headers and the few model, state and result headers they include: no
  # internals of the engine's step (the stepper, the chain Delassus, block Thomas, the stage
  # clock, the solver), the driver, the renderer, the figures, the outputs' writers or the
  # command line.
  for f in include/snakesim/figures include/snakesim/render include/snakesim/apps \
           include/snakesim/sim include/snakesim/sweep include/snakesim/base \
           include/snakesim/engine/dense_lu.hpp include/snakesim/engine/stepper.hpp \
           include/snakesim/engine/chain_delassus.hpp include/snakesim/engine/block_thomas.hpp \
           include/snakesim/engine/stage_clock.hpp include/snakesim/engine/solver.hpp \
           include/snakesim/engine/runner.hpp include/snakesim/engine/ledger.hpp \
           include/snakesim/output/ledger_writers.hpp include/snakesim/output/csv_writer.hpp; do
    [[ ! -e $prefix/$f ]] || { echo "test_package[$name]: $f is installed, but it is internal" >&2; exit 1; }
  done
  for f in snakesim scene simulation controller state result; do
    [[ -e $prefix/include/snakesim/$f.hpp ]] \
      || { echo "test_package[$name]: missing public $f.hpp" >&2; exit 1; }
  done
  echo "test_package[$name]: $(find "$prefix/include" -name '*.hpp' | wc -l) headers installed"
  # The examples, configured with nothing but the tree.
  local ex=$work/examples-$name
  cmake -S examples/cpp -B "$ex" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release \
    > "$ex.configure.log" || { cat "$ex.configure.log"; exit 1; }
  grep "snakesim " "$ex.configure.log" || true
  cmake --build "$ex" -j"$(nproc)" > "$ex.build.log" || { cat "$ex.build.log"; exit 1; }
  local scenes=$prefix/share/snakesim/scenes
  echo "test_package[$name]: step_scene paper.json 2 s"
  "$ex/step_scene" "$scenes/paper.json" 2 | tail -3
  echo "test_package[$name]: own_controller open_ground.json 10 s"
  "$ex/own_controller" "$scenes/open_ground.json" 10 0 1 | tail -2
  "$prefix/bin/snakesim" validate "$scenes/paper.json"
  # The installed command line finds its plugins in ../lib/snakesim/ (FCL for the cylinders, the
  # renderer for the frames), wherever the prefix is.
  for f in render fcl mesh; do
    [[ -n $(find "$prefix" -name "snakesim_$f.so") ]] \
      || { echo "test_package[$name]: no snakesim_$f.so" >&2; exit 1; }
  done
  "$prefix/bin/snakesim" run "$scenes/paper.json" --out "$work/run-$name" --duration 0.1 --quiet \
    --frames --width 64 --height 48 --fps 10
  [[ -s $work/run-$name/frames/frame_00000.png ]] \
    || { echo "test_package[$name]: no frame from the plugin" >&2; exit 1; }
  echo "test_package[$name]: bin/snakesim run --frames with its plugins: ok"
  local pydir
  pydir=$(find "$prefix" -name 'snakesim.cpython-*.so' -printf '%h\n' | head -1)
  if [[ -z $pydir ]]; then
    echo "test_package[$name]: no Python module in the install (not built)"
    return
  fi
  echo "test_package[$name]: Python module from $pydir"
  ( cd "$work" && PYTHONPATH=$pydir /usr/bin/python3 -c \
      "import snakesim, sys; assert snakesim.__file__.startswith(sys.argv[1]), snakesim.__file__; print('  import snakesim', snakesim.__version__, 'from', snakesim.__file__)" "$prefix" )
  PYTHONPATH=$pydir /usr/bin/python3 examples/python/amplitude_study.py --scene "$scenes/paper.json" \
    --duration 2 --amplitudes 20,30,40 --plot "$work/amplitude_study-$name.png"
  PYTHONPATH=$pydir /usr/bin/python3 examples/python/what_if.py --scene "$scenes/paper.json" \
    --before 1 --after 1
  PYTHONPATH=$pydir /usr/bin/python3 examples/python/contact_reactive.py \
    --scene "$scenes/paper.json" --duration 2
  PYTHONPATH=$pydir /usr/bin/python3 examples/python/run_folder.py \
    --scene "$scenes/open_ground.json" --out "$work/py_run-$name" --duration 1 \
    --snakesim "$prefix/bin/snakesim"
  [[ -s $work/py_run-$name/summary.json && -s $work/py_run-$name/trajectory.csv ]] \
    || { echo "test_package[$name]: run_folder.py wrote no run folder" >&2; exit 1; }
}

prefix=$work/prefix
cmake --install "$build" --prefix "$prefix" > "$work/install.log"
test_tree "$prefix" prefix

if [[ $no_deb == 1 ]]; then
  echo "test_package: --no-deb: the .deb not tested"
elif ! command -v cpack > /dev/null || ! command -v dpkg-deb > /dev/null; then
  echo "test_package: no cpack or dpkg-deb: the .deb not tested"
else
  ( cd "$build" && cpack -G DEB -B "$work/deb" > "$work/cpack.log" ) \
    || { cat "$work/cpack.log"; exit 1; }
  deb=$(find "$work/deb" -maxdepth 1 -name 'snakesim_*.deb' | head -1)
  [[ -n $deb ]] || { echo "test_package: cpack made no .deb" >&2; cat "$work/cpack.log"; exit 1; }
  echo "test_package: $(basename "$deb") ($(du -h "$deb" | cut -f1)):"
  dpkg-deb -f "$deb" Package Version Architecture Depends | sed 's/^/  /'
  # Debian's own places: the module where /usr/bin/python3 looks without PYTHONPATH.
  dpkg-deb -c "$deb" > "$work/deb.list"
  echo "  $(wc -l < "$work/deb.list") entries"
  grep -q './usr/lib/python3/dist-packages/snakesim.cpython-' "$work/deb.list" \
    || { echo "test_package: the .deb has no module in /usr/lib/python3/dist-packages" >&2; exit 1; }
  dpkg-deb -x "$deb" "$work/debroot"
  test_tree "$work/debroot/usr" deb
fi
echo "test_package: ok"
