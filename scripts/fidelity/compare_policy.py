#!/usr/bin/python3
"""Does a policy trained here deliver the same in the authors' environment? The question behind the
state differences we keep (the crop, the camera model: docs/SIMULATION.md): if their state and ours
differed in a way that mattered to a trained policy, it would deliver less on theirs.

  compare_policy.py --anchor DIR --model learner/pretrained/small_empty.pt --ours eval.json \\
                    --episodes 20 --out DIR [--env SmallEmpty]

Plays --episodes episodes of their environment (episode k seeded k) with the policy acting greedily on
their state (authors_env.py policy; records appended to DIR/authors_episodes.jsonl, so an interrupted
run continues where it stopped), and sets them beside our evaluation of the same policy (a sam_eval
eval.json). Prints a Markdown table: cubes per episode (mean, std, standard error), steps, collision
share; the difference of the means in standard errors. Their layouts are theirs (their RNG), so the
two are compared as samples of the same room, not episode by episode.
"""
import argparse
import json
import math
import statistics
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent


def summary(cubes, steps, collision_share, full):
    n = len(cubes)
    std = statistics.stdev(cubes)
    return {'episodes': n, 'mean': statistics.fmean(cubes), 'std': std, 'se': std / math.sqrt(n),
            'steps': statistics.fmean(steps), 'collision_share': collision_share,
            'all_cubes': sum(c == full for c in cubes)}


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--anchor', required=True, help="folder where ../shared/anchor/build.sh built their environment")
    parser.add_argument('--model', required=True)
    parser.add_argument('--ours', required=True, help="sam_eval's eval.json for the same policy and room")
    parser.add_argument('--episodes', type=int, default=20)
    parser.add_argument('--env', default='SmallEmpty')
    parser.add_argument('--out', required=True)
    args = parser.parse_args()
    if args.episodes < 2:
        parser.error(f'--episodes must be at least 2 (a spread is needed); got {args.episodes}')
    ours = json.loads(Path(args.ours).read_text())
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    records_path = out / 'authors_episodes.jsonl'
    records = [json.loads(line) for line in records_path.read_text().splitlines()] if records_path.exists() else []
    if len(records) < args.episodes:
        with open(records_path, 'a') as records_file:
            subprocess.run(['/usr/bin/python3', str(HERE / 'authors_env.py'), '--anchor', args.anchor, 'policy',
                            '--env', args.env, '--model', args.model, '--episodes', str(args.episodes - len(records)),
                            '--seed', str(len(records))], stdout=records_file, check=False)
        records = [json.loads(line) for line in records_path.read_text().splitlines()]
    records = records[:args.episodes]
    if len(records) < 2:
        sys.exit(f'compare_policy: only {len(records)} episodes of theirs in {records_path}')
    cubes = [r['cubes'] for r in records]
    full = max(cubes + ours['cubes_per_episode'])
    steps = [r['steps'] for r in records]
    theirs = summary(cubes, steps, sum(r['collisions'] for r in records) / sum(steps), full)
    mine = summary(ours['cubes_per_episode'], ours['steps_per_episode'], ours['behaviour']['collision_share'], full)
    difference = mine['mean'] - theirs['mean']
    z = difference / math.hypot(mine['se'], theirs['se'])
    print(f"| {args.env}, {Path(args.model).name}, greedy | episodes | cubes per episode (mean ± std) | "
          f"standard error | episodes with all {full} | steps per episode | collision share |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for name, s in (("ours (sam_eval)", mine), ("the authors' environment", theirs)):
        print(f"| {name} | {s['episodes']} | {s['mean']:.2f} ± {s['std']:.2f} | {s['se']:.2f} | {s['all_cubes']} | "
              f"{s['steps']:.0f} | {s['collision_share']:.3f} |")
    print(f"\nours − theirs: {difference:+.2f} cubes per episode, {z:+.2f} standard errors of the difference")
    (out / 'summary.json').write_text(json.dumps({'ours': mine, 'theirs': theirs, 'difference': difference,
                                                  'z': z}, indent=1) + '\n')


if __name__ == '__main__':
    main()
