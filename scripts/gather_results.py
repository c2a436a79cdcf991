#!/usr/bin/python3
"""Gathers sam_eval summaries (<root>/<experiment>/run<k>/eval/eval.json) into the paper's
tables as Markdown: cubes per episode, mean +- std over runs of each run's mean.

  scripts/gather_results.py runs/experiments > results.md
"""
import argparse
import json
import pathlib
import statistics

ENVIRONMENTS = ['small_empty', 'small_columns', 'large_columns', 'large_divider']
TABLES = [
    ('Table I: movement and action space',
     [('', 'Ours'), ('no_sp_movement', 'No SP movement'), ('fixed_step_size', 'Fixed step size'),
      ('steering_commands', 'Steering commands')]),
    ('Table II: shortest-path components',
     [('', 'Ours'), ('no_sp_from_agent', 'No SP from agent'), ('no_sp_to_receptacle', 'No SP to receptacle'),
      ('no_sp_in_rewards', 'No SP in rewards'), ('no_sp_components', 'No SP components')]),
    ('Table III: partial rewards', [('', 'Ours'), ('no_partial_rewards', 'No partial rewards')]),
    ('Table IV: steering commands and SP components',
     [('steering_commands', 'Steering commands'),
      ('steering_commands-no_sp_components', 'Steering commands, no SP components')]),
]


def run_means(root, experiment):
    means = []
    for path in sorted((root / experiment).glob('run*/eval/eval.json')):
        means.append(json.loads(path.read_text())['mean'])
    return means


def cell(means):
    if not means:
        return '—'
    if len(means) == 1:
        return '{:.2f} (1 run)'.format(means[0])
    return '{:.2f} ± {:.2f} ({} runs)'.format(statistics.mean(means), statistics.stdev(means), len(means))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('root', help='directory holding <experiment>/run<k>/eval/eval.json')
    args = parser.parse_args()
    root = pathlib.Path(args.root)
    for title, columns in TABLES:
        print('### ' + title + '\n')
        print('| Environment | ' + ' | '.join(label for _, label in columns) + ' |')
        print('| --- |' + ' --- |' * len(columns))
        for env in ENVIRONMENTS:
            cells = [cell(run_means(root, env + ('-' + suffix if suffix else ''))) for suffix, _ in columns]
            print('| {} | {} |'.format(env, ' | '.join(cells)))
        print()


if __name__ == '__main__':
    main()
