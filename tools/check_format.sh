#!/usr/bin/env bash
# Checks that every C++ file of the project is as clang-format 14 formats it with the repository's
# .clang-format (the one formatting file everyone uses). Lists the files that differ and exits 1;
# exits 77 (CTest: skipped) when clang-format 14 is not installed, since another version formats
# differently. To fix: clang-format-14 -i --style=file FILE...
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
FORMAT=$(command -v clang-format-14 || true)
if [[ -z $FORMAT ]]; then
  echo "check_format: clang-format-14 not found (Debian package clang-format-14): skipped"
  exit 77
fi
cd "$ROOT"
mapfile -t files < <(find framework modules skinning tools bridges tests \
  -path tools/validator/node_modules -prune -o \( -name '*.cpp' -o -name '*.h' \) -print | sort)
differ=()
for f in "${files[@]}"; do
  "$FORMAT" --style=file "$f" | cmp -s - "$f" || differ+=("$f")
done
if ((${#differ[@]})); then
  printf '%s\n' "${differ[@]/%/: not as clang-format-14 --style=file formats it}"
  echo "check_format: ${#differ[@]} of ${#files[@]} C++ files differ (fix: clang-format-14 -i --style=file FILE...)"
  exit 1
fi
echo "check_format: all ${#files[@]} C++ files are formatted"
