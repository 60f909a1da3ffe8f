#!/usr/bin/env bash
# Fails when a C++ source or header in git differs from .clang-format's layout (clang-format,
# Debian's package; `bash tools/check_format.sh --fix` rewrites the files in place instead).
set -euo pipefail
cd "$(dirname "$0")/.."
# Layouts differ between clang-format versions: the files are kept in clang-format 14's
# (Debian 12's package, what CI installs); another version only formats (--fix) or is skipped.
major="$(clang-format --version | sed -n 's/.*version \([0-9]*\).*/\1/p')"
mapfile -t files < <(git ls-files '*.cpp' '*.hpp' '*.h')
if [ "${1:-}" = "--fix" ]; then
  clang-format -i "${files[@]}"
  exit 0
fi
if [ "$major" != "14" ]; then
  echo "check_format: skipped: clang-format $major here, the layout is clang-format 14's" >&2
  exit 0
fi
bad=0
for f in "${files[@]}"; do
  if ! clang-format --dry-run --Werror "$f" >/dev/null 2>&1; then
    echo "check_format: $f is not formatted (bash tools/check_format.sh --fix)" >&2
    bad=$((bad + 1))
  fi
done
if [ "$bad" -gt 0 ]; then
  echo "check_format: $bad of ${#files[@]} files need clang-format" >&2
  exit 1
fi
echo "check_format: ${#files[@]} files formatted"
