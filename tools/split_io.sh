#!/usr/bin/env bash
# tools/split_io.sh: split io/ by concept (issue 30), mechanically, on whatever tree it runs on.
#
#   bash tools/split_io.sh          (from anywhere inside a git work tree; idempotent)
#
# Folders, lowest layer first (each may include only those before it; tests/include_layers_test.sh):
#   base/     the small shared seams: png_header (figures and render/), csv_number (scene and output)
#   scene/    the scene loader and writer, its sections, limits, overrides, the obstacle field,
#             gait tables, meshes
#   output/   the output-file scheme, the writers and their columns, the run folder, summary.json
#   sweep/    the sweep spec, results, resume, the scheduler and its transport
#   figures/  plots, gnuplot, footprints, the sweep figure
# and the terminal progress bar goes to apps/ (only apps use it; the tests compile it in).
#
# A file of io/ the script does not know is placed by its name (scene_*, mesh*, gait_*,
# obstacle_* -> scene; output_*, run_*, columns*, *_writer(s), summary* -> output; sweep_* ->
# sweep; plot_*, gnuplot*, footprint*, figure* -> figures; png_*, csv_* -> base; progress* ->
# apps; anything else -> output), then raised to the highest folder among the io/ headers it
# includes, so that its includes still point down. Every decision is printed.
#
# Then every mention of a moved path in the tree's sources, scripts, CMake files and docs is
# rewritten (`io/scene.hpp` -> `scene/scene.hpp`, `io/scene_json` -> `scene/scene_json`, the
# globs `io/*.cpp` -> one glob per folder), the moved C++ files are re-sorted by clang-format
# (their #include order changes), and the old -> new list is kept in tools/io_moves.txt (the
# second run reads it back, so a run on a tree already split only re-checks the mentions).
# Mentions of io/ it could not map are listed at the end for a human.
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"
moves_file=tools/io_moves.txt
folders=(base scene output sweep figures)
all_src_globs() { # the globs replacing io/*.EXT
  local ext=$1 out="" f
  for f in "${folders[@]}"; do out+="$f/*.$ext "; done
  printf '%s' "${out% }"
}
rank() {
  case $1 in
    base) echo 0 ;; scene) echo 1 ;; output) echo 2 ;; sweep) echo 3 ;; figures) echo 4 ;;
    apps) echo 9 ;; *) echo -1 ;;
  esac
}

# The files known today (issue 30's table); a stem's .cpp and .hpp go together.
declare -A known=(
  [csv_number]=base [png_header]=base
  [scene]=scene [scene_gait]=scene [scene_ground]=scene [scene_json]=scene [scene_limits]=scene
  [scene_obstacles]=scene [scene_options]=scene [scene_override]=scene [scene_reader]=scene
  [scene_sections]=scene [scene_snake]=scene [scene_terrain]=scene [obstacle_field]=scene
  [gait_table]=scene [mesh]=scene
  [output_file]=output [columns]=output [joint_writer]=output [ledger_writers]=output
  [run_folder]=output [run_writers]=output [version]=output [csv_writer]=output
  [summary]=output
  [sweep_spec]=sweep [sweep_results]=sweep [sweep_scheduler]=sweep [sweep_transport]=sweep
  [sweep_codec]=sweep [sweep_hash]=sweep [sweep_resume]=sweep
  [plot]=figures [plot_cg]=figures [plot_cg_paths]=figures [plot_common]=figures
  [plot_contacts]=figures [plot_data]=figures [plot_energy]=figures [plot_joint_angles]=figures
  [plot_propulsion]=figures [plot_propulsion_impulse]=figures [plot_run]=figures
  [plot_snapshots]=figures [gnuplot]=figures [footprint]=figures [sweep_plot]=figures
  [progress]=apps
)
by_name() {
  case $1 in
    scene_* | scene | mesh* | gait_* | obstacle_*) echo scene ;;
    sweep_*) echo sweep ;;
    plot_* | plot | gnuplot* | footprint* | figure*) echo figures ;;
    output_* | run_* | columns* | *_writer | *_writers | summary* | csv_writer*) echo output ;;
    png_* | csv_*) echo base ;;
    progress*) echo apps ;;
    *) echo output ;;
  esac
}

# --- 1. decide where each io/ file goes --------------------------------------------------
declare -A dest=()
stems=()
if [ -d io ]; then
  while IFS= read -r f; do
    s=${f##*/}
    s=${s%.*}
    [[ -n ${dest[$s]+x} ]] && continue
    stems+=("$s")
    if [[ -n ${known[$s]+x} ]]; then
      dest[$s]=${known[$s]}
    else
      dest[$s]=$(by_name "$s")
      echo "split_io: io/$s.* is not in the script's table: '${dest[$s]}/' by its name"
    fi
  done < <(find io -maxdepth 1 -type f \( -name '*.cpp' -o -name '*.hpp' -o -name '*.h' \) | sort)
  # Raise the unknown ones above every io/ header they include (to a fixed point).
  changed=1
  while [ $changed -eq 1 ]; do
    changed=0
    for s in "${stems[@]}"; do
      [[ -n ${known[$s]+x} ]] && continue
      for inc in $(grep -hoE '#[[:space:]]*include[[:space:]]*"io/[A-Za-z0-9_]+\.(hpp|h)"' io/"$s".* 2>/dev/null |
                     sed -E 's/.*"io\/([A-Za-z0-9_]+)\..*/\1/' | sort -u); do
        [[ $inc == "$s" || -z ${dest[$inc]+x} || ${dest[$inc]} == apps ]] && continue
        if [ "$(rank "${dest[$inc]}")" -gt "$(rank "${dest[$s]}")" ]; then
          echo "split_io: io/$s.* includes io/$inc.hpp (${dest[$inc]}/): raised to ${dest[$inc]}/"
          dest[$s]=${dest[$inc]}
          changed=1
        fi
      done
    done
  done
fi

# --- 2. move them (git mv keeps the history) ---------------------------------------------
touch "$moves_file"
new_moves=$(mktemp)
trap 'rm -f "$new_moves"' EXIT
for s in "${stems[@]}"; do
  d=${dest[$s]}
  mkdir -p "$d"
  for f in io/"$s".cpp io/"$s".hpp io/"$s".h; do
    [ -e "$f" ] || continue
    to=$d/${f#io/}
    if [ -e "$to" ]; then
      echo "split_io: $to exists already; io/${f#io/} left where it is" >&2
      continue
    fi
    if git ls-files --error-unmatch "$f" > /dev/null 2>&1; then
      git mv "$f" "$to"
    else
      mv "$f" "$to"
      git add "$to"
    fi
    echo "$f -> $to" >> "$new_moves"
    echo "split_io: moved $f -> $to"
  done
done
if [ -s "$new_moves" ]; then
  cat "$moves_file" "$new_moves" | grep -v '^#' | sort -u > "$moves_file.tmp" || true
  {
    echo "# io/ split by concept (issue 30, tools/split_io.sh): old path -> new path"
    cat "$moves_file.tmp"
  } > "$moves_file"
  rm -f "$moves_file.tmp"
fi
rmdir io 2> /dev/null && echo "split_io: io/ is empty and removed" || true
[ -d io ] && echo "split_io: io/ still holds: $(ls io | tr '\n' ' ')" >&2

# --- 3. rewrite every mention of a moved path --------------------------------------------
# One sed rule per stem: io/STEM followed by a non-name character (so io/scene does not touch
# io/scene_json, and a second run finds nothing to do).
sed_rules=$(mktemp)
trap 'rm -f "$new_moves" "$sed_rules"' EXIT
grep -v '^#' "$moves_file" | while read -r from _ to; do
  s=${from#io/}
  s=${s%.*}
  d=${to%%/*}
  echo "s#(^|[^A-Za-z0-9_.])io/$s([^A-Za-z0-9_]|\$)#\\1$d/$s\\2#g"
done | sort -u > "$sed_rules"
# Name prefixes (docs: `io/plot_<name>.cpp`), after the stems so io/sweep_plot is already done.
cat >> "$sed_rules" << 'EOF'
s#(^|[^A-Za-z0-9_.])io/plot_#\1figures/plot_#g
s#(^|[^A-Za-z0-9_.])io/scene_#\1scene/scene_#g
s#(^|[^A-Za-z0-9_.])io/sweep_#\1sweep/sweep_#g
EOF
# The globs of the whole folder, in CMake and shell scripts.
cat >> "$sed_rules" << EOF
s#(^|[^A-Za-z0-9_.])io/\\*\\.cpp#\\1$(all_src_globs cpp)#g
s#(^|[^A-Za-z0-9_.])io/\\*\\.hpp#\\1$(all_src_globs hpp)#g
EOF
mapfile -t texts < <(git ls-files -co --exclude-standard '*.cpp' '*.hpp' '*.h' '*.sh' '*.cmake' \
                       '*.in' '*.md' '*.py' '*.txt' '*.yml' '*.toml' '*.pyi' |
                     grep -vE '^(tools/split_io\.sh|tools/io_moves\.txt)$' || true)
touched=()
for f in "${texts[@]}"; do
  [ -f "$f" ] || continue
  grep -qE '(^|[^A-Za-z0-9_.])io/' "$f" || continue
  before=$(md5sum < "$f")
  sed -E -i -f "$sed_rules" "$f"
  [ "$(md5sum < "$f")" != "$before" ] && touched+=("$f")
done
[ ${#touched[@]} -gt 0 ] && echo "split_io: rewrote the io/ paths in ${#touched[@]} files: ${touched[*]}"

# --- 4. the build: the tests compile what moved to apps/ ---------------------------------
for f in $(grep -v '^#' "$moves_file" | awk '$3 ~ /^apps\/.*\.cpp$/ {print $3}'); do
  if ! grep -qF "list(APPEND SNAKESIM_TEST_SRC $f)" CMakeLists.txt; then
    sed -i -E "/file\(GLOB SNAKESIM_TEST_SRC/a\\  list(APPEND SNAKESIM_TEST_SRC $f)" CMakeLists.txt
    echo "split_io: CMakeLists.txt: the tests compile $f (it left io/ for apps/)"
  fi
done
# CMake's comments on the io/ folder.
sed -i -E 's#^(\#[[:space:]]+snake_io[[:space:]]+)io/:.*#\1base/ scene/ output/ sweep/ figures/: scene files, outputs, sweeps, figures.#' CMakeLists.txt
sed -i -E 's#^\# io/: scene files.*#\# base/ < scene/ < output/ < sweep/ < figures/ (docs/architecture.md): one library, snake_io.#' CMakeLists.txt

# --- 5. the docs' descriptions of the folder ----------------------------------------------
if grep -q '^| `io/` |' docs/architecture.md 2> /dev/null; then
  rows=$(mktemp)
  cat > "$rows" << 'EOF'
| `base/` | `snake_io` | the two seams shared below the folders: `base/png_header` (PNG headers, read by the snapshot figure and by render/) and `base/csv_number` (numbers in CSV, read by terrain and gait tables, written by the writers). | `geometry/`, `engine/`, `base/` |
| `scene/` | `snake_io` | scene files: `scene/scene.cpp` loads and validates, one file per section (`scene_snake.cpp`, `scene_gait.cpp`, `scene_ground.cpp`, `scene_options.cpp`, `scene_obstacles.cpp`, `scene_terrain.cpp`, the generated `obstacle_field.cpp`), all read with `scene/scene_reader.hpp`'s `ObjectReader`, which records every key looked up; duplicate keys by a SAX pass; the scene writer (`scene_json`), limits, `--set` overrides, gait tables, meshes (assimp). | the above, `scene/`, nlohmann-json, assimp |
| `output/` | `snake_io` | what a run writes: the one atomic output-file scheme (`output/output_file.hpp`), the `CsvWriter` base and the writers (`run_writers`, `joint_writer`, `ledger_writers`) with their columns (`output/columns.cpp`, shipped as columns.json), the run folder and summary.json (`run_folder`), the version string. | the above, `output/` |
| `sweep/` | `snake_io` | sweeps: the spec and its expansion (`sweep_spec`), results and their files (`sweep_results`), the scheduler and its transport. | the above, `sweep/` |
| `figures/` | `snake_io` | figures: the plots of a run (`plot_*.cpp`, `figures/plot.hpp`), their data, gnuplot, footprints, the figure of a sweep (`sweep_plot`). | the above, `figures/` |
EOF
  sed -i -e '/^| `io\/` |/{r '"$rows" -e 'd}' docs/architecture.md
  rm -f "$rows"
  echo "split_io: docs/architecture.md: the io/ row is now one row per folder"
fi
# The layer table's "may include" column: io/ is now the five folders.
sed -i 's#`io/`#`base/` to `figures/`#g' docs/architecture.md
sed -i 's#`io/` (scene files, writers, plots, progress)#`base/`, `scene/`, `output/`, `sweep/`, `figures/` (shared seams, scene files, outputs, sweeps, figures; one library)#' README.md

# --- 6. clang-format: the moved includes sort differently --------------------------------
if command -v clang-format > /dev/null; then
  mapfile -t cxx < <(printf '%s\n' "${touched[@]}" | grep -E '\.(cpp|hpp|h)$' || true)
  [ ${#cxx[@]} -gt 0 ] && clang-format -i "${cxx[@]}"
fi

# --- 7. what is left for a human --------------------------------------------------------
left=$(git ls-files -co --exclude-standard | grep -vE '^(tools/split_io\.sh|tools/io_moves\.txt)$' |
       grep -E '\.(cpp|hpp|h|sh|cmake|in|md|py|txt)$' |
       xargs -r grep -nE '(^|[^A-Za-z0-9_.])io/' 2> /dev/null |
       grep -vE 'https?://' || true)
if [ -n "$left" ]; then
  echo "split_io: mentions of io/ left (not a moved file; review by hand):"
  echo "$left" | sed 's/^/  /'
fi
echo "split_io: done ($(grep -vc '^#' "$moves_file") moves in $moves_file)"
