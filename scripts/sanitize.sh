#!/usr/bin/env bash
# Builds sam with sanitizers in a build folder of its own and runs the tests under them.
#   scripts/sanitize.sh address,undefined                 every test, AddressSanitizer + UBSan (build-asan)
#   scripts/sanitize.sh thread                            every test, ThreadSanitizer (build-tsan)
#   scripts/sanitize.sh thread '^concurrency\.'           the tests whose names match a ctest regex
#   scripts/sanitize.sh thread -L server                  any other ctest arguments (here: by label)
# SAM_SANITIZE_TARGETS="tests/server/all ..." builds only those Ninja targets (default: everything);
# SAM_BUILD_JOBS and SAM_TEST_JOBS as in scripts/test.sh. Reports name the suppression files below
# scripts/sanitizers/, which list only what uninstrumented system libraries report, each with why.
# Exits with ctest's status: non-zero when a test fails or a sanitizer reports.
set -euo pipefail
cd "$(dirname "$0")/.."

usage() { echo "usage: $0 address|undefined|address,undefined|thread [ctest regex | ctest arguments...]" >&2; exit 2; }
[ $# -ge 1 ] || usage
mode=$1
shift
case "$mode" in
  address | undefined | address,undefined | undefined,address) build_dir=${SAM_BUILD_DIR:-build-asan} ;;
  thread) build_dir=${SAM_BUILD_DIR:-build-tsan} ;;
  *) usage ;;
esac
ctest_args=()
if [ $# -ge 1 ] && [ "${1#-}" = "$1" ]; then
  ctest_args=(-R "$1")
  shift
fi
ctest_args+=("$@")

suppressions=$PWD/scripts/sanitizers
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
# The learner (LibTorch) is left out of ThreadSanitizer builds: LibTorch and OpenMP are not built with
# it, and every report from them would be theirs. AddressSanitizer and UBSan build it.
learner=ON
[ "$mode" = thread ] && learner=OFF
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "${launcher[@]}" \
  -DSAM_SANITIZE="$mode" -DSAM_BUILD_LEARNER="$learner" >/dev/null
read -r -a targets <<< "${SAM_SANITIZE_TARGETS:-all}"
cmake --build "$build_dir" -j "${SAM_BUILD_JOBS:-2}" --target "${targets[@]}"

# halt_on_error / abort_on_error: a report fails the test that caused it, not only a line in its log.
# (Not fast_unwind_on_malloc=0: the slow unwinder allocates inside libgcc's unwinder lock and
# deadlocks when Mesa's LLVM registers its JIT frames.)
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1"
# OpenCV's gPhoto2 video backend autodetects USB cameras whenever a source is opened; its port
# plugins (dlopened and closed again, so their frames are "<unknown module>" in a report) and
# libusb keep what they allocate until exit. The bridge never uses gPhoto2 cameras.
export OPENCV_VIDEOIO_PRIORITY_GPHOTO2=0
export LSAN_OPTIONS="suppressions=$suppressions/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$suppressions/ubsan.supp"
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$suppressions/tsan.supp:print_suppressions=0"
start=$(date +%s)
status=0
ctest --test-dir "$build_dir" --output-on-failure -j "${SAM_TEST_JOBS:-2}" --timeout 900 "${ctest_args[@]}" || status=$?
echo "sanitize: $mode tests took $(( $(date +%s) - start )) s (exit $status)"
exit "$status"
