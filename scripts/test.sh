#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine, checks the formatting, builds everything with warnings as errors,
# runs every test, then the concurrency, worker-pool, instance-registry and log-limiter tests again
# under ThreadSanitizer.
#   scripts/test.sh
# SAM_BUILD_DIR, SAM_BUILD_JOBS and SAM_TEST_JOBS choose the build folder and the parallelism;
# SAM_SKIP_TSAN=1 leaves out the ThreadSanitizer pass (a quicker local run).
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/setup.sh
bash scripts/check_format.sh
build_dir=${SAM_BUILD_DIR:-build}
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSAM_WERROR=ON
cmake --build "$build_dir" -j "${SAM_BUILD_JOBS:-2}"
ctest --test-dir "$build_dir" --output-on-failure -j "${SAM_TEST_JOBS:-2}" --timeout 600

# ThreadSanitizer over the code with the most threads: the concurrency primitives, the server's
# worker pool, instance registry and log limiter, and the idle timeout (the housekeeping thread
# closing instances, on the test's own time). Only what those tests need is built (no learner, no
# bridge). The other gRPC end-to-end tests are left out: under ThreadSanitizer a step is several
# times slower, and their 120 s per test then fail on time, not on races (EnvServerConcurrency,
# EnvServerShutdown on a loaded 2-core machine); run them with scripts/sanitize.sh thread -L server
# on a quiet one.
if [ "${SAM_SKIP_TSAN:-0}" != 1 ]; then
  SAM_BUILD_DIR=build-tsan SAM_SANITIZE_TARGETS="sam_server_concurrency_tests sam_server_service_tests" \
    bash scripts/sanitize.sh thread \
    '^(concurrency\.|PinnedWorkerPool\.|InstanceRegistry\.|LogRateLimiter\.|EnvServerLimits\.IdleInstances)'
fi
