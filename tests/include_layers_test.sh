#!/usr/bin/env bash
# The layers of docs/architecture.md: geometry/ < engine/ < io/ < render/, sim/ < apps/.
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
check geometry 'engine|io|render|sim|apps|python'
check engine 'io|render|sim|apps|python'
check io 'render|sim|apps|python'
check render 'sim|apps|python'
check sim 'render|apps|python'
fcl=$(grep -rlE '^[[:space:]]*#[[:space:]]*include[[:space:]]*<(fcl|ccd)/' \
        geometry engine io render sim apps python --include='*.hpp' --include='*.cpp' 2>/dev/null |
      grep -vE '^geometry/fcl_[^/]*\.cpp$' || true)
if [ -n "$fcl" ]; then
  echo "FCL is only for geometry/fcl_*.cpp; also included by:"
  echo "$fcl"
  fail=1
fi
[ $fail -eq 0 ] && echo "layers: every include points down"
exit $fail
