"""Runs one episode of random actions against a running sam_env_server.

    sam-random-episode --address 127.0.0.1:50051 --seed 0
    python3 -m sam_client.random_episode --address 127.0.0.1:50051 --env SmallEmpty

Without --env the instance is the server's default (its --env). The token comes from
--token-file, else $SAM_TOKEN.
"""
import argparse
import sys


def play(env, seed=0, max_steps=1000):
    """(steps, total_reward, cubes, terminated, truncated) of one random episode on env."""
    import numpy as np

    rng = np.random.default_rng(seed)
    obs, info = env.reset(seed=seed)
    assert obs.shape == env.observation_space.shape and obs.dtype == np.float32
    total_reward, steps = 0.0, 0
    terminated = truncated = False
    while not (terminated or truncated) and steps < max_steps:
        obs, reward, terminated, truncated, info = env.step(int(rng.integers(env.action_space.n)))
        total_reward += reward
        steps += 1
    return steps, total_reward, info["cumulative_cubes"], terminated, truncated


def run_episode(address, env_name="", seed=0, max_steps=1000, token=None, **channel_options):
    """play() on a new instance at address (env_name "" = the server's default)."""
    from sam_client.env import SamEnv

    with SamEnv(address, env_name=env_name, seed=seed, token=token, **channel_options) as env:
        return play(env, seed, max_steps)


def main(argv=None):
    parser = argparse.ArgumentParser(prog="sam-random-episode", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--address", default="127.0.0.1:50051", help="host:port of the server")
    parser.add_argument("--env", default="", help="preset (SmallEmpty, SmallColumns, LargeColumns, "
                        "LargeDivider); default: the server's own --env")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--max-steps", type=int, default=1000)
    parser.add_argument("--token-file", default=None, help="file holding the server's bearer token "
                        "(default: $SAM_TOKEN)")
    parser.add_argument("--token", default=None, help=argparse.SUPPRESS)  # visible in ps; kept for old callers
    parser.add_argument("--tls-root-cert", default=None, help="PEM root certificate of a TLS server")
    parser.add_argument("--tls-server-name", default=None, help="name to check in the server's certificate")
    args = parser.parse_args(argv)

    from sam_client._proto import StubsNotFound
    try:
        from sam_client.env import SamEnv, read_token_file
    except StubsNotFound as error:
        sys.exit(f"sam-random-episode: {error}")
    token = read_token_file(args.token_file) if args.token_file else args.token
    import grpc
    try:
        with SamEnv(args.address, env_name=args.env, seed=args.seed, token=token,
                    tls_root_certs=args.tls_root_cert, tls_server_name=args.tls_server_name) as env:
            env_name = env.env_name
            steps, reward, cubes, terminated, truncated = play(env, args.seed, args.max_steps)
    except grpc.RpcError as error:
        sys.exit(f"sam-random-episode: {args.address}: {error.code().name}: {error.details()}")
    end = "all cubes delivered" if terminated else "inactivity cutoff" if truncated else "step limit"
    print(f"{env_name} seed {args.seed}: {steps} steps, reward {reward:.3f}, "
          f"{cubes} cubes, ended by {end}")


if __name__ == "__main__":
    main()
