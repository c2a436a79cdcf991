#!/usr/bin/python3
"""Runs one episode of random actions against a running sam_env_server (compatibility entry
point; installed, the same is `sam-random-episode` or `python3 -m sam_client.random_episode`).

    /usr/bin/python3 scripts/python/random_episode.py --address 127.0.0.1:50051 --seed 0
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from sam_client.random_episode import main, run_episode  # noqa: E402,F401

if __name__ == "__main__":
    main()
