#!/usr/bin/python3
"""Runs one episode of random actions against a running sam_env_server.

    SAM_PYTHON_STUBS=build/generated/python /usr/bin/python3 scripts/python/random_episode.py \
        --address 127.0.0.1:50051 --env SmallEmpty --seed 0
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import numpy as np  # noqa: E402

from sam_env_client import SamEnv  # noqa: E402


def run_episode(address, env_name, seed, max_steps, token=None):
    """Returns (steps, total_reward, cubes, terminated, truncated) of one random episode."""
    rng = np.random.default_rng(seed)
    with SamEnv(address, env_name=env_name, seed=seed, token=token) as env:
        obs, info = env.reset(seed=seed)
        assert obs.shape == env.observation_shape and obs.dtype == np.float32
        total_reward, steps = 0.0, 0
        terminated = truncated = False
        while not (terminated or truncated) and steps < max_steps:
            obs, reward, terminated, truncated, info = env.step(int(rng.integers(env.action_space_n)))
            total_reward += reward
            steps += 1
        return steps, total_reward, info["cumulative_cubes"], terminated, truncated


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--address", default="127.0.0.1:50051")
    parser.add_argument("--env", default="SmallEmpty")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--max-steps", type=int, default=1000)
    parser.add_argument("--token", default=None)
    args = parser.parse_args()
    steps, reward, cubes, terminated, truncated = run_episode(
        args.address, args.env, args.seed, args.max_steps, args.token)
    end = "all cubes delivered" if terminated else "inactivity cutoff" if truncated else "step limit"
    print(f"{args.env} seed {args.seed}: {steps} steps, reward {reward:.3f}, {cubes} cubes, ended by {end}")


if __name__ == "__main__":
    main()
