#!/usr/bin/env bash
# Builds tests/server/fuzz_handlers.cpp as a real libFuzzer binary with clang against the
# libraries of a GCC build (same libstdc++), then fuzzes the handlers for SECONDS.
#   tests/server/run_libfuzzer.sh [BUILD_DIR=build] [SECONDS=60]
# The build dir must have built sam_fuzz_handlers (for its link line and generated headers).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
build="$(cd "${1:-$root/build}" && pwd)"
seconds="${2:-60}"
libs="$(grep -A8 '^build tests/server/sam_fuzz_handlers:' "$build/build.ninja" | sed -n 's/^ *LINK_LIBRARIES = //p')"
[ -n "$libs" ] || { echo "no link line for sam_fuzz_handlers in $build/build.ninja; build it first" >&2; exit 1; }
out="$build/tests/server/sam_libfuzzer_handlers"
(cd "$build" && clang++ -std=c++20 -O1 -g -fsanitize=fuzzer -I"$root" -I"$build/generated" \
  "$root/tests/server/fuzz_handlers.cpp" "$root/tests/server/test_server.cpp" $libs -o "$out")
corpus="$build/tests/server/fuzz_corpus"
mkdir -p "$corpus"
"$out" -max_total_time="$seconds" -seed=1 -max_len=256 -print_final_stats=1 "$corpus" 2> >(grep -v 'libprotobuf ERROR' >&2)
