#!/usr/bin/python3
"""Runs a list of experiments: for each config and each run index, trains with sam_learner and
then evaluates the policy with sam_eval. Finished steps are skipped, so the command can be
re-run after an interruption (an interrupted training resumes from its latest checkpoint).

  scripts/run_experiments.py config/experiments/base/*.yml --runs 5 --out runs/paper
  scripts/run_experiments.py --list experiments.txt --runs 1 --set network=small --envs 2

Layout: <out>/<experiment_name>/run<k>/ (the run directory) with eval/eval.json inside.
"""
import argparse
import pathlib
import subprocess
import sys

import yaml


def binary(build_dir, name):
    path = pathlib.Path(build_dir) / 'learner' / name
    if not path.exists():
        sys.exit('{} not found; build it or pass --build-dir'.format(path))
    return str(path)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('configs', nargs='*', help='experiment YAML files')
    parser.add_argument('--list', help='file with one config path per line (# comments allowed)')
    parser.add_argument('--runs', type=int, default=1, help='training runs per experiment (seeds 0..runs-1)')
    parser.add_argument('--out', default='runs/experiments', help='root of the run directories')
    parser.add_argument('--set', action='append', default=[], help='key=value passed to sam_learner')
    parser.add_argument('--envs', type=int, default=1, help='in-process instances per run')
    parser.add_argument('--servers', help='remote sam_env_servers for training and evaluation')
    parser.add_argument('--envs-per-server', type=int, default=1)
    parser.add_argument('--episodes', type=int, default=20, help='evaluation episodes')
    parser.add_argument('--device', default='auto')
    parser.add_argument('--build-dir', default='build')
    parser.add_argument('--dry-run', action='store_true', help='print the commands only')
    args = parser.parse_args()

    configs = list(args.configs)
    if args.list:
        for line in pathlib.Path(args.list).read_text().splitlines():
            line = line.split('#')[0].strip()
            if line:
                configs.append(line)
    if not configs:
        parser.error('no experiment configs given')
    learner, evaluator = binary(args.build_dir, 'sam_learner'), binary(args.build_dir, 'sam_eval')
    remote = []
    if args.servers:
        remote = ['--servers', args.servers, '--envs-per-server', str(args.envs_per_server)]

    for config in configs:
        name = yaml.safe_load(pathlib.Path(config).read_text())['experiment_name']
        for run in range(args.runs):
            run_dir = pathlib.Path(args.out) / name / 'run{}'.format(run)
            overrides = ['--set', 'seed={}'.format(run)] + [x for kv in args.set for x in ('--set', kv)]
            if (run_dir / 'success').exists():
                train = None
            elif (run_dir / 'checkpoints' / 'latest').exists():
                train = [learner, '--resume', str(run_dir), '--no-progress']
            else:
                train = [learner, '--config', config, '--out', str(run_dir), '--envs', str(args.envs),
                         '--device', args.device, '--no-progress'] + overrides + remote
            evaluate = [evaluator, '--model', str(run_dir / 'policy.pt'), '--episodes', str(args.episodes),
                        '--device', args.device, '--out', str(run_dir / 'eval')] + remote
            for command in [train, None if (run_dir / 'eval' / 'eval.json').exists() else evaluate]:
                if command is None:
                    continue
                print('+ ' + ' '.join(command), flush=True)
                if not args.dry_run:
                    subprocess.run(command, check=True)


if __name__ == '__main__':
    main()
