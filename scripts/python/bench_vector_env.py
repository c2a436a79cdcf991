#!/usr/bin/python3
"""Steps per second of SamVectorEnv against the simulation's own throughput on the same cores.

For each instance count K (default 1, 2, 4, 8), in turns, so that a change of load hits both:

* vector: a SamVectorEnv of K instances over --servers local sam_env_server processes, random
  actions, stepped for --seconds (after a reset and a few warm-up steps): K x batches / seconds;
* in-process: K sam_bench_env processes at once (the simulation without gRPC or Python, each
  stepping its own environment with random actions): K x (N - 1) / (T_N - T_1), where T_N is the
  wall time until all K processes have taken N steps and T_1 until they have taken one (the
  difference takes out each process's start, EGL set-up and first reset). N is chosen so that
  a run takes about --seconds.

    /usr/bin/python3 scripts/python/bench_vector_env.py --server-binary build/server/service/sam_env_server \\
        --bench-env-binary build/server/tools/sam_bench_env --seconds 8

Both sides run with LP_NUM_THREADS=1 (one Mesa rasteriser thread per camera) unless it is set.
Prints one JSON line per measurement, then a Markdown table with the vector/in-process ratio.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))


def vector_steps_per_second(addresses, num_envs, env_name, seconds, seed):
    from sam_client import SamVectorEnv
    with SamVectorEnv(addresses, num_envs, env_name=env_name, seed=seed) as envs:
        envs.reset(seed=seed)
        envs.action_space.seed(seed)
        for _ in range(3):
            envs.step(envs.action_space.sample())
        batches, start = 0, time.perf_counter()
        while time.perf_counter() - start < seconds:
            envs.step(envs.action_space.sample())
            batches += 1
        return num_envs * batches / (time.perf_counter() - start)


def in_process_wall_s(binary, num_envs, env_name, steps, seed):
    start = time.perf_counter()
    processes = [subprocess.Popen([binary, "--env", env_name, "--steps", str(steps), "--seed", str(seed + k)],
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL) for k in range(num_envs)]
    failed = [p.args for p in processes if p.wait() != 0]
    if failed:
        raise RuntimeError(f"sam_bench_env failed: {failed}")
    return time.perf_counter() - start


def in_process_steps_per_second(binary, num_envs, env_name, steps, seed):
    full = in_process_wall_s(binary, num_envs, env_name, steps, seed)
    start_up = in_process_wall_s(binary, num_envs, env_name, 1, seed)
    return num_envs * (steps - 1) / (full - start_up)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--server-binary", required=True)
    parser.add_argument("--bench-env-binary", required=True)
    parser.add_argument("--env", default="SmallEmpty")
    parser.add_argument("--counts", default="1,2,4,8", help="instance counts, separated by commas")
    parser.add_argument("--servers", type=int, default=1, help="sam_env_server processes the instances share")
    parser.add_argument("--server-threads", type=int, default=0, help="each server's --threads (0 = cores)")
    parser.add_argument("--seconds", type=float, default=8.0, help="seconds per measurement")
    parser.add_argument("--rounds", type=int, default=1, help="measurements of each kind per count (median)")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    counts = [int(c) for c in args.counts.split(",")]
    if args.servers < 1 or min(counts) < 1:
        parser.error("--servers and every count must be at least 1")

    os.environ.setdefault("LP_NUM_THREADS", "1")
    sys.path.insert(0, HERE)
    from sam_client.server_process import ServerProcess
    servers = [ServerProcess(args.server_binary, "--threads", str(args.server_threads), "--env", args.env,
                             stderr=subprocess.DEVNULL) for _ in range(args.servers)]
    rows = []
    try:
        addresses = [server.address for server in servers]
        for count in counts:
            vector, in_process = [], []
            for round_ in range(args.rounds):
                vector.append(vector_steps_per_second(addresses, count, args.env, args.seconds, args.seed + round_))
                steps = max(50, round(vector[-1] / count * args.seconds))
                in_process.append(in_process_steps_per_second(args.bench_env_binary, count, args.env, steps,
                                                              args.seed + round_))
                print(json.dumps({"instances": count, "servers": args.servers, "round": round_,
                                  "vector_steps_per_s": round(vector[-1], 1),
                                  "in_process_steps_per_s": round(in_process[-1], 1),
                                  "in_process_steps_each": steps, "load_average_1min": os.getloadavg()[0]}),
                      flush=True)
            rows.append((count, statistics.median(vector), statistics.median(in_process)))
    finally:
        for server in servers:
            server.stop()
    print(f"\n{args.env}, {args.servers} server(s), LP_NUM_THREADS={os.environ['LP_NUM_THREADS']}, "
          f"{args.seconds:g} s per measurement, median of {args.rounds}:\n")
    print("| instances | SamVectorEnv steps/s | in-process (sam_bench_env) steps/s | ratio |")
    print("| --- | --- | --- | --- |")
    for count, vector, in_process in rows:
        print(f"| {count} | {vector:.1f} | {in_process:.1f} | {vector / in_process:.2f} |")


if __name__ == "__main__":
    main()
