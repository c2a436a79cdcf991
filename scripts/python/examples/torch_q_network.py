#!/usr/bin/python3
"""A fully convolutional Q-network (PyTorch) learning online from a SamVectorEnv: epsilon-greedy
pixels for every instance at once, one-step TD targets, and the one rule that next-step
auto-reset asks of a learner: the step after an episode's end only resets that instance, so it
is not a transition.

    /usr/bin/python3 scripts/python/examples/torch_q_network.py --servers 127.0.0.1:50051,127.0.0.1:50052 --steps 200

Needs Debian's python3-torch (apt-get install python3-torch). A demonstration of the loop, not
the paper's training: sam_learner (docs/LEARNER.md) is that.
"""
import argparse
import os
import sys

import numpy as np
import torch
from torch import nn

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from sam_client import SamVectorEnv  # noqa: E402


class QNetwork(nn.Module):
    """State (N, C, 96, 96) -> one Q value per pixel, (N, 96 * 96)."""

    def __init__(self, channels: int):
        super().__init__()
        self.layers = nn.Sequential(nn.Conv2d(channels, 16, 3, padding=1), nn.ReLU(),
                                    nn.Conv2d(16, 16, 3, padding=2, dilation=2), nn.ReLU(),
                                    nn.Conv2d(16, 1, 1))

    def forward(self, states: torch.Tensor) -> torch.Tensor:
        return self.layers(states).flatten(1)


def train(envs, steps, epsilon=0.2, gamma=0.9, seed=0):
    """Returns the mean TD loss of the last ten updates."""
    torch.manual_seed(seed)
    rng = np.random.default_rng(seed)
    q_network = QNetwork(envs.single_observation_space.shape[0])
    optimizer = torch.optim.Adam(q_network.parameters(), lr=1e-3)
    num_actions = envs.single_action_space.n
    obs, _ = envs.reset(seed=seed)
    just_reset = np.zeros(envs.num_envs, dtype=bool)  # this step only resets these instances
    losses = []
    for _ in range(steps):
        states = torch.from_numpy(obs)
        with torch.no_grad():
            greedy = q_network(states).argmax(dim=1).numpy()
        explore = rng.random(envs.num_envs) < epsilon
        actions = np.where(explore, rng.integers(num_actions, size=envs.num_envs), greedy)
        next_obs, rewards, terminated, truncated, infos = envs.step(actions)
        valid = torch.from_numpy(~just_reset)
        if valid.any():
            with torch.no_grad():
                best_next = q_network(torch.from_numpy(next_obs)).max(dim=1).values
            targets = torch.from_numpy(rewards).float() + gamma * torch.from_numpy(~terminated).float() * best_next
            predicted = q_network(states).gather(1, torch.from_numpy(actions).long()[:, None])[:, 0]
            loss = nn.functional.smooth_l1_loss(predicted[valid], targets[valid])
            optimizer.zero_grad()
            loss.backward()
            optimizer.step()
            losses.append(loss.item())
        just_reset = terminated | truncated
        obs = next_obs
    return float(np.mean(losses[-10:]))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--servers", default="127.0.0.1:50051", help="HOST:PORT of each server, separated by commas")
    parser.add_argument("--num-envs", type=int, default=8)
    parser.add_argument("--steps", type=int, default=200, help="batched steps")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    with SamVectorEnv(args.servers, args.num_envs, seed=args.seed) as envs:
        loss = train(envs, args.steps, seed=args.seed)
    print(f"{args.steps} steps of {args.num_envs} instances: mean TD loss of the last ten updates {loss:.4f}")


if __name__ == "__main__":
    main()
