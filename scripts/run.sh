#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: set up, build, train a policy, evaluate it, and
# write the pictures. Usage: scripts/run.sh
#   SAM_EXPERIMENT  experiment YAML      (default config/experiments/base/small_empty.yml)
#   SAM_NETWORK     paper | unet | small (default: unet on a CPU machine, paper with CUDA). With
#                   unet, the CPU recipe of docs/RESULTS.md: Adam at 2.5e-4 without weight
#                   decay, channels-last memory, one LibTorch thread; paper and small train with
#                   the config's SGD.
#   SAM_TRANSITIONS learning transitions after the random warm-up (total_timesteps, as in the
#                   authors' files; default 30000 with unet, 10000 with small, else the config's).
#                   The run takes learning_starts (1000) random transitions more than this.
#   SAM_SEED        training seed: network init, exploration, minibatches (default 0)
#   SAM_RUN_DIR     output folder        (default runs/main-<experiment>, -s<seed> for another seed)
# Rerunning resumes an interrupted run; with another SAM_TRANSITIONS it continues the run to
# the new budget; with another SAM_NETWORK it refuses (use another SAM_RUN_DIR).
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/setup.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo
cmake --build build -j "${SAM_BUILD_JOBS:-2}"

experiment=${SAM_EXPERIMENT:-config/experiments/base/small_empty.yml}
name=$(basename "$experiment" .yml)
seed=${SAM_SEED:-0}
[[ "$seed" =~ ^[0-9]+$ ]] || { echo "run.sh: SAM_SEED must be a non-negative integer; got '$seed'" >&2; exit 2; }
default_run_dir=runs/main-$name
[ "$seed" != 0 ] && default_run_dir+=-s$seed
run_dir=${SAM_RUN_DIR:-$default_run_dir}
if [ -z "${SAM_NETWORK:-}" ]; then
  if command -v nvidia-smi >/dev/null 2>&1 && nvidia-smi >/dev/null 2>&1; then SAM_NETWORK=paper; else SAM_NETWORK=unet; fi
fi
transitions=${SAM_TRANSITIONS:-}
overrides=(--set "network=$SAM_NETWORK" --set "seed=$seed")
threads=()
case "$SAM_NETWORK" in
  unet)
    [ -z "$transitions" ] && transitions=30000
    # No weight decay: Adam's coupled L2 empties most convolutions (docs/RESULTS.md).
    overrides+=(--set optimizer=adam --set learning_rate=0.00025 --set weight_decay=0
                --set memory_format=channels_last)
    threads=(--threads 1)  # one thread updates faster than two on these cores (docs/BENCHMARKS.md)
    ;;
  small) [ -z "$transitions" ] && transitions=10000 ;;
esac
[ -n "$transitions" ] && overrides+=(--set "total_timesteps=$transitions")

# A first look at the environment: one short episode with pictures of every step.
build/server/tools/sam_env_tool --env SmallEmpty --seed 0 --steps 10 --out "$run_dir/environment_preview" >/dev/null

config_value() { sed -n "s/^$1: *//p" "$run_dir/config.yml" | head -1; }
if [ -e "$run_dir/checkpoints/latest" ]; then
  run_network=$(config_value network)
  run_transitions=$(config_value total_timesteps)
  if [ "$run_network" != "$SAM_NETWORK" ]; then
    echo "run.sh: $run_dir holds a run of the '$run_network' network; SAM_NETWORK is '$SAM_NETWORK'." >&2
    echo "run.sh: set SAM_RUN_DIR to a new folder (or remove $run_dir) to train another network." >&2
    exit 2
  fi
  if [ -n "$transitions" ] && [ "$run_transitions" != "$transitions" ]; then
    echo "run.sh: continuing $run_dir from its budget of $run_transitions learning transitions to $transitions" >&2
    build/learner/sam_learner --resume "$run_dir" --set "total_timesteps=$transitions" "${threads[@]}" >/dev/null
  elif [ -e "$run_dir/success" ]; then
    echo "run.sh: $run_dir already finished its $run_transitions learning transitions; evaluating it again" >&2
  else
    echo "run.sh: resuming the interrupted run in $run_dir" >&2
    build/learner/sam_learner --resume "$run_dir" "${threads[@]}" >/dev/null
  fi
else
  build/learner/sam_learner --config "$experiment" "${overrides[@]}" "${threads[@]}" --out "$run_dir" >/dev/null
fi
# The evaluation of the paper's tables is 20 episodes; 100 (seeds 0-99) give a mean to about 0.1 cube.
build/learner/sam_eval --model "$run_dir/policy.pt" --episodes 100 --seed 0 --video --pictures 5 "${threads[@]}" >/dev/null
/usr/bin/python3 scripts/plot_training.py "$run_dir" --out "$run_dir/training_curves.png" >/dev/null

cat >&2 <<SUMMARY

run.sh: done. Everything is in $run_dir:
  policy.pt                         the trained policy (TorchScript; see README "Use the policy")
  training_curves.png               cubes per episode and loss against transitions
  episodes.csv, steps.csv           the same numbers as CSV; tensorboard/ for TensorBoard
  eval/eval.json                    evaluation over 100 episodes: cubes per episode (mean, std), distance,
                                    every episode, and what the policy did (collisions, pushes, targets)
  eval/cubes_vs_distance.png        the paper's cubes-versus-distance curve
  eval/episode_0.*                  a video of the first evaluation episode
  eval/q_maps/                      state and Q-map pictures of its first greedy steps
  environment_preview/              pictures of a short random episode
  checkpoints/                      the last two checkpoints (rerun this script to resume)
SUMMARY
