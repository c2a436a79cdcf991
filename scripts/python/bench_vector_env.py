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

Each side's CPU time per step is measured too (vector: the client process and the server
processes, apart; in-process: the sam_bench_env children, less their one-step runs). On a
machine shared with other work the wall-clock rates follow how the scheduler shares the cores
out (K processes against the server's worker threads), so the CPU ratios give the throughput
each would reach on cores of its own: in-process / (client + server) against the bare
simulation, server / (client + server) against the server's own throughput (what it steps
when its client costs nothing on the same cores).

    /usr/bin/python3 scripts/python/bench_vector_env.py --server-binary build/server/service/sam_env_server \\
        --bench-env-binary build/server/tools/sam_bench_env --seconds 8

Both sides run with LP_NUM_THREADS=1 (one Mesa rasteriser thread per camera) unless it is set.
Prints one JSON line per measurement, then a Markdown table with the vector/in-process ratio.
"""
import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))


def process_cpu_s(pid):
    """User + system CPU seconds of a running process (Linux /proc)."""
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def children_cpu_s():
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def vector_run(servers, num_envs, env_name, seconds, seed):
    """(steps/s, client CPU ms per step, servers' CPU ms per step)."""
    from sam_client import SamVectorEnv
    with SamVectorEnv([server.address for server in servers], num_envs, env_name=env_name, seed=seed) as envs:
        envs.reset(seed=seed)
        envs.action_space.seed(seed)
        for _ in range(3):
            envs.step(envs.action_space.sample())
        client_cpu, server_cpu = time.process_time(), sum(process_cpu_s(server.process.pid) for server in servers)
        batches, start = 0, time.perf_counter()
        while time.perf_counter() - start < seconds:
            envs.step(envs.action_space.sample())
            batches += 1
        elapsed = time.perf_counter() - start
        client_cpu = time.process_time() - client_cpu
        server_cpu = sum(process_cpu_s(server.process.pid) for server in servers) - server_cpu
        steps = num_envs * batches
        return steps / elapsed, 1000 * client_cpu / steps, 1000 * server_cpu / steps


def in_process_wall_and_cpu_s(binary, num_envs, env_name, steps, seed):
    cpu, start = children_cpu_s(), time.perf_counter()
    processes = [subprocess.Popen([binary, "--env", env_name, "--steps", str(steps), "--seed", str(seed + k)],
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL) for k in range(num_envs)]
    failed = [p.args for p in processes if p.wait() != 0]
    if failed:
        raise RuntimeError(f"sam_bench_env failed: {failed}")
    return time.perf_counter() - start, children_cpu_s() - cpu


def in_process_run(binary, num_envs, env_name, steps, seed):
    """(steps/s, CPU ms per step), the one-step runs' start-up taken out."""
    full_wall, full_cpu = in_process_wall_and_cpu_s(binary, num_envs, env_name, steps, seed)
    start_wall, start_cpu = in_process_wall_and_cpu_s(binary, num_envs, env_name, 1, seed)
    steps_taken = num_envs * (steps - 1)
    return steps_taken / (full_wall - start_wall), 1000 * (full_cpu - start_cpu) / steps_taken


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--server-binary", required=True)
    parser.add_argument("--bench-env-binary", required=True)
    parser.add_argument("--env", default="SmallEmpty")
    parser.add_argument("--counts", default="1,2,4,8", help="instance counts, separated by commas")
    parser.add_argument("--servers", type=int, default=1, help="sam_env_server processes the instances share")
    parser.add_argument("--server-threads", type=int, default=0,
                        help="each server's --threads (0 = cores; on a machine shared with other work, the largest "
                        "count gives the server as many runnable threads as the in-process side has processes)")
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
        for count in counts:
            vector, in_process = [], []
            for round_ in range(args.rounds):
                vector.append(vector_run(servers, count, args.env, args.seconds, args.seed + round_))
                steps = max(50, round(vector[-1][0] / count * args.seconds))
                in_process.append(in_process_run(args.bench_env_binary, count, args.env, steps, args.seed + round_))
                print(json.dumps({"instances": count, "servers": args.servers, "round": round_,
                                  "vector_steps_per_s": round(vector[-1][0], 1),
                                  "client_cpu_ms_per_step": round(vector[-1][1], 3),
                                  "server_cpu_ms_per_step": round(vector[-1][2], 3),
                                  "in_process_steps_per_s": round(in_process[-1][0], 1),
                                  "in_process_cpu_ms_per_step": round(in_process[-1][1], 3),
                                  "in_process_steps_each": steps, "load_average_1min": os.getloadavg()[0]}),
                      flush=True)
            rows.append((count, *(statistics.median(run[k] for run in vector) for k in (0, 1, 2)),
                         *(statistics.median(run[k] for run in in_process) for k in (0, 1))))
    finally:
        for server in servers:
            server.stop()
    print(f"\n{args.env}, {args.servers} server(s) with --threads {args.server_threads}, "
          f"LP_NUM_THREADS={os.environ['LP_NUM_THREADS']}, {args.seconds:g} s per measurement, "
          f"median of {args.rounds}:\n")
    print("| instances | SamVectorEnv steps/s | in-process steps/s | ratio | CPU ms/step: client | server "
          "| in-process | CPU ratio: in-process / vector | server / vector |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for count, vector, client_cpu, server_cpu, in_process, in_process_cpu in rows:
        vector_cpu = client_cpu + server_cpu
        print(f"| {count} | {vector:.1f} | {in_process:.1f} | {vector / in_process:.2f} | {client_cpu:.2f} | "
              f"{server_cpu:.2f} | {in_process_cpu:.2f} | {in_process_cpu / vector_cpu:.2f} | "
              f"{server_cpu / vector_cpu:.2f} |")

if __name__ == "__main__":
    main()
