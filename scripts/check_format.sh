#!/usr/bin/env bash
# Checks that every tracked C++ file is formatted as .clang-format says (clang-format-14); exits 1
# naming the files that drift. CI runs it (scripts/test.sh).
#   scripts/check_format.sh          check
#   scripts/check_format.sh --fix    reformat those files in place
# Generated code (protobuf/gRPC stubs under the build folder) is not tracked, so it is not checked;
# nothing third-party is vendored in the tree.
set -euo pipefail
cd "$(dirname "$0")/.."

formatter=${SAM_CLANG_FORMAT:-clang-format-14}
command -v "$formatter" >/dev/null || { echo "check_format: $formatter not found (scripts/setup.sh installs it)" >&2; exit 2; }

mapfile -t files < <(git ls-files -- '*.cpp' '*.cc' '*.h' '*.hpp')
if [ "${1:-}" = "--fix" ]; then
  "$formatter" -i "${files[@]}"
  echo "check_format: formatted ${#files[@]} files"
  exit 0
fi
[ $# -eq 0 ] || { echo "usage: $0 [--fix]" >&2; exit 2; }

# One run over every file; each drift is reported as "FILE:LINE:COL: error: code should be clang-formatted".
report=$("$formatter" --dry-run --Werror "${files[@]}" 2>&1) && status=0 || status=$?
if [ "$status" -ne 0 ]; then
  mapfile -t drifted < <(printf '%s\n' "$report" | sed -n 's/^\([^:]*\):[0-9]*:[0-9]*: error: code should be clang-formatted.*/\1/p' | sort -u)
  if [ ${#drifted[@]} -eq 0 ]; then
    printf '%s\n' "$report" >&2  # clang-format itself failed (a bad .clang-format, an unreadable file)
    exit 2
  fi
  echo "check_format: ${#drifted[@]} of ${#files[@]} files are not formatted as .clang-format says:" >&2
  printf '  %s\n' "${drifted[@]}" >&2
  echo "check_format: see the changes with '$formatter FILE | diff FILE -'; apply them with '$0 --fix'" >&2
  exit 1
fi
echo "check_format: all ${#files[@]} files formatted"
