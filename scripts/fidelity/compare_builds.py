#!/usr/bin/python3
"""Two builds of our simulation on the same work: the CPU each takes for the same recorded cases.

  /usr/bin/python3 scripts/fidelity/compare_builds.py --before OLD/sam_fidelity_probe \\
      --after NEW/sam_fidelity_probe --cases fidelity-out/our_cases_input_SmallEmpty.jsonl \\
      [--straight] [--free-run] [--chunk 50] [--repeats 2] [--core 1]

Why not two sam_bench_env runs: a change that rounds differently draws different episodes, and
the median step of a run moves with them by more than most speed-ups; and this VM has slow spells
of a minute or two. Here both builds replay the same cases (a scene and an action each, as
compare.py writes them: our_cases_input_<room>.jsonl, recorded with --straight), split into chunks
that run alternately on the two builds, chunk by chunk, so that a slow spell meets both. The
figure is the ratio of the process CPU time (step_cpu_ms) of the two runs of each chunk: its median
and quartiles over all chunks and repeats. With --free-run each chunk loads only its first scene of
a layout and plays on from there (sam_fidelity_probe cases --free-run), as an episode does, with
resting cubes asleep; a replay of every case starts each with its cubes awake (docs/SIMULATION.md),
which weighs their contacts more. Free-running is the same work only for builds that compute the
same bits. The physics steps of both sides are printed too: if they
differ by more than a percent, the builds did not do the same work.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path


def run_chunk(probe, chunk_path, straight, free_run, core):
    command = [str(probe), 'cases', '--cases', str(chunk_path)] + (['--straight'] if straight else [])
    command += ['--free-run'] if free_run else []
    if core is not None:
        command = ['taskset', '-c', str(core)] + command
    environment = dict(os.environ, LP_NUM_THREADS='1')
    result = subprocess.run(command, capture_output=True, text=True, env=environment)
    if result.returncode != 0:
        raise RuntimeError(f'{" ".join(command)} exited with {result.returncode}: {result.stderr.strip()}')
    records = [json.loads(line) for line in result.stdout.splitlines() if line.strip()]
    return sum(r['step_cpu_ms'] for r in records), sum(r['physics_steps'] for r in records), len(records)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--before', required=True, type=Path, help='sam_fidelity_probe of the baseline build')
    parser.add_argument('--after', required=True, type=Path, help='sam_fidelity_probe of the build measured')
    parser.add_argument('--cases', required=True, type=Path, help='JSON lines with env, scene and action')
    parser.add_argument('--straight', action='store_true', help="straight-line movement (compare.py's cases)")
    parser.add_argument('--free-run', action='store_true',
                        help="play on from each chunk's first scene of a layout instead of loading every case's")
    parser.add_argument('--chunk', type=int, default=50, help='cases per chunk (default 50)')
    parser.add_argument('--repeats', type=int, default=2, help='runs of every chunk on each build (default 2)')
    parser.add_argument('--core', type=int, help='pin both builds to this core (taskset)')
    args = parser.parse_args()
    for name in ('before', 'after'):
        if not os.access(getattr(args, name), os.X_OK):
            parser.error(f'--{name} {getattr(args, name)} is not an executable file')
    if args.chunk < 1 or args.repeats < 1:
        parser.error(f'--chunk ({args.chunk}) and --repeats ({args.repeats}) must be at least 1')
    lines = [line for line in args.cases.read_text().splitlines() if line.strip()]
    if not lines:
        parser.error(f'--cases {args.cases} has no cases')

    ratios = []
    totals = {'before': [0.0, 0, 0], 'after': [0.0, 0, 0]}
    with tempfile.TemporaryDirectory() as folder:
        chunks = []
        for start in range(0, len(lines), args.chunk):
            path = Path(folder) / f'chunk_{start:06d}.jsonl'
            path.write_text('\n'.join(lines[start:start + args.chunk]) + '\n')
            chunks.append(path)
        for _ in range(args.repeats):
            for path in chunks:
                cpu = {}
                for side in ('before', 'after'):
                    cpu_ms, physics_steps, cases = run_chunk(getattr(args, side), path, args.straight, args.free_run,
                                                             args.core)
                    cpu[side] = cpu_ms
                    totals[side][0] += cpu_ms
                    totals[side][1] += physics_steps
                    totals[side][2] += cases
                if cpu['before'] > 0:
                    ratios.append(cpu['after'] / cpu['before'])

    print(f'{args.cases.name}: {len(lines)} cases in {len(chunks)} chunks of up to {args.chunk}, '
          f'{args.repeats} run(s) of each on each build')
    for side in ('before', 'after'):
        cpu_ms, physics_steps, cases = totals[side]
        print(f'  {side}: {cpu_ms / 1000:.2f} s of CPU, {physics_steps} physics steps in {cases} cases '
              f'({1000 * cpu_ms / max(physics_steps, 1):.1f} us a physics step)')
    if not ratios:
        print('  no chunk took measurable CPU on the baseline build')
        return 1
    quartiles = statistics.quantiles(ratios, n=4) if len(ratios) > 1 else [ratios[0]] * 3
    print(f'  CPU after / before, per chunk: median {statistics.median(ratios):.3f} '
          f'(quartiles {quartiles[0]:.3f}-{quartiles[2]:.3f}, {len(ratios)} chunk pairs)')
    before_steps, after_steps = totals['before'][1], totals['after'][1]
    if before_steps and abs(after_steps - before_steps) > 0.01 * before_steps:
        print(f'  warning: the physics steps differ by more than 1% ({before_steps} against {after_steps}): '
              f'the two builds did not do the same work')
    return 0


if __name__ == '__main__':
    sys.exit(main())
