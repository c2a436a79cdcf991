#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: set up, build, train a policy, evaluate it, and
# write the pictures. Usage: scripts/run.sh
#   SAM_EXPERIMENT  experiment YAML      (default config/experiments/base/small_empty.yml)
#   SAM_NETWORK     paper | small        (default: small on a CPU machine, paper with CUDA)
#   SAM_TRANSITIONS training transitions (default 10000 with the small network, else the config's)
#   SAM_RUN_DIR     output folder        (default runs/main-<experiment>)
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/setup.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo
cmake --build build -j "${SAM_BUILD_JOBS:-2}"

experiment=${SAM_EXPERIMENT:-config/experiments/base/small_empty.yml}
name=$(basename "$experiment" .yml)
run_dir=${SAM_RUN_DIR:-runs/main-$name}
if [ -z "${SAM_NETWORK:-}" ]; then
  if command -v nvidia-smi >/dev/null 2>&1 && nvidia-smi >/dev/null 2>&1; then SAM_NETWORK=paper; else SAM_NETWORK=small; fi
fi
overrides=(--set "network=$SAM_NETWORK")
if [ -n "${SAM_TRANSITIONS:-}" ]; then
  overrides+=(--set "total_timesteps=$SAM_TRANSITIONS")
elif [ "$SAM_NETWORK" = small ]; then
  overrides+=(--set "total_timesteps=10000")
fi

# A first look at the environment: one short episode with pictures of every step.
build/server/tools/sam_env_tool --env SmallEmpty --seed 0 --steps 10 --out "$run_dir/environment_preview"

if [ -e "$run_dir/checkpoints/latest" ]; then
  build/learner/sam_learner --resume "$run_dir"
else
  build/learner/sam_learner --config "$experiment" "${overrides[@]}" --out "$run_dir"
fi
build/learner/sam_eval --model "$run_dir/policy.pt" --video
echo "run: training outputs, policy.pt and eval/ are in $run_dir"
