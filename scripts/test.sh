#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine, builds everything and runs every test. Usage: scripts/test.sh
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/setup.sh
build_dir=${SAM_BUILD_DIR:-build}
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo
cmake --build "$build_dir" -j "${SAM_BUILD_JOBS:-2}"
ctest --test-dir "$build_dir" --output-on-failure -j "${SAM_TEST_JOBS:-2}" --timeout 600
