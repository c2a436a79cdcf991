#!/usr/bin/env bash
# Coverage-guided fuzzing of the Environment handlers (tests/server/service/fuzz_handlers.cpp) with
# clang's libFuzzer. Every library the handlers reach (service, simulation, wire, proto) is
# built with clang under -fsanitize=fuzzer-no-link,address,undefined in BUILD_DIR, so coverage
# guides the fuzzer through the server's code, not only through the target file.
#   tests/server/service/run_libfuzzer.sh [SECONDS=60] [BUILD_DIR=build-libfuzzer]
# Installs clang-14 and libclang-rt-14-dev (Debian) when missing (as root). Prints libFuzzer's final statistics; the
# corpus it grows is kept in BUILD_DIR/fuzz_corpus for the next run.
set -euo pipefail
root="$(cd "$(dirname "$0")/../../.." && pwd)"
seconds="${1:-60}"
build="${2:-$root/build-libfuzzer}"
if ! command -v clang++-14 >/dev/null || ! ls /usr/lib/llvm-14/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a >/dev/null 2>&1; then
  apt-get -o DPkg::Lock::Timeout=900 update -qq
  DEBIAN_FRONTEND=noninteractive apt-get -o DPkg::Lock::Timeout=900 install -y -qq clang-14 libclang-rt-14-dev >/dev/null
fi
sanitizers="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
  -DCMAKE_C_FLAGS="$sanitizers" -DCMAKE_CXX_FLAGS="$sanitizers" \
  -DSAM_LIBFUZZER=ON -DSAM_BUILD_LEARNER=OFF >/dev/null
cmake --build "$build" -j "${SAM_BUILD_JOBS:-2}" --target sam_fuzz_handlers
corpus="$build/fuzz_corpus"
mkdir -p "$corpus"
# Leaks at exit belong to Mesa's and gRPC's process-wide singletons, not to a request.
ASAN_OPTIONS="detect_leaks=0:${ASAN_OPTIONS:-}" \
  "$build/tests/server/service/sam_fuzz_handlers" -max_total_time="$seconds" -seed=1 -max_len=512 \
  -print_final_stats=1 -timeout=30 "$corpus" 2> >(grep -v 'libprotobuf ERROR' >&2)
