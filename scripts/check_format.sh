#!/usr/bin/env bash
# Fails (exit 1) when a C++ file of the repository differs from what clang-format writes.
# The formatter is pinned: Debian 12's clang-format-14 (scripts/bootstrap.sh installs it), since
# other versions format the same .clang-format differently. scripts/check_format.sh --fix
# rewrites the files instead.
set -euo pipefail
cd "$(dirname "$0")/.."
formatter=clang-format-14
if ! command -v "$formatter" >/dev/null; then
  echo "check_format: $formatter not found (scripts/bootstrap.sh installs it)" >&2
  exit 2
fi
mapfile -t files < <(git ls-files -- '*.cpp' '*.hpp')
if [ "${1:-}" = --fix ]; then
  "$formatter" -i "${files[@]}"
  exit 0
fi
if ! "$formatter" --dry-run --Werror "${files[@]}"; then
  echo "check_format: the files above are not formatted; run scripts/check_format.sh --fix" >&2
  exit 1
fi
echo "check_format: ${#files[@]} files formatted"
