#!/usr/bin/env bash
# The layers of docs/architecture.md: geometry/ < engine/ < base/ < scene/ < output/ < sweep/ <
# figures/ < render/, sim/ < include/snakesim/ (the public headers) < apps/, python/.
# Fails (exit 1) when a source file under one of them includes a header of a layer above it,
# or when a file outside geometry/fcl_*.cpp (and the tests) includes FCL.
# Usage: include_layers_test.sh <source tree>
set -u
root=${1:?usage: include_layers_test.sh <source tree>}
cd "$root" || exit 2
fail=0
# check <folder> <folders it must not include, as an extended regex alternation>
check() {
  local dir=$1 forbidden=$2
  [ -d "$dir" ] || return 0
  local hits
  hits=$(grep -rnE "^[[:space:]]*#[[:space:]]*include[[:space:]]*[\"<]($forbidden)/" "$dir" \
           --include='*.hpp' --include='*.cpp' --include='*.h' || true)
  if [ -n "$hits" ]; then
    echo "$dir/ may not include $forbidden:"
    echo "$hits"
    fail=1
  fi
}
# The layers, lowest first; a folder may include its own layer and those before it. render/ and
# sim/ are side by side: neither includes the other.
layers=(geometry engine base scene output sweep figures render sim include apps python)
above() { # the folders above layer index $1, as an alternation
  local i out=""
  for ((i = $1 + 1; i < ${#layers[@]}; i++)); do out+="${layers[$i]}|"; done
  echo "${out%|}"
}
for ((k = 0; k < ${#layers[@]}; k++)); do
  dir=${layers[$k]}
  case $dir in
    render) check render "$(above "$k")" ;;                 # sim|include|apps|python
    sim) check sim "render|$(above "$k")" ;;                # render|include|apps|python
    apps | python) ;;                                       # the top: anything below
    *) check "$dir" "$(above "$k")" ;;
  esac
done
fcl=$(grep -rlE '^[[:space:]]*#[[:space:]]*include[[:space:]]*<(fcl|ccd)/' \
        geometry engine base scene output sweep figures render sim include apps python --include='*.hpp' --include='*.cpp' 2>/dev/null |
      grep -vE '^geometry/fcl_[^/]*\.cpp$' || true)
if [ -n "$fcl" ]; then
  echo "FCL is only for geometry/fcl_*.cpp; also included by:"
  echo "$fcl"
  fail=1
fi
[ $fail -eq 0 ] && echo "layers: every include points down"
exit $fail
