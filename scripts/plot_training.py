#!/usr/bin/python3
"""Plots training curves of one or more runs from their CSV logs: cubes per episode (with a
moving average) and loss against transitions, one PNG.

  scripts/plot_training.py runs/a runs/b --out curves.png [--window 10]
"""
import argparse
import csv
import pathlib

import matplotlib

matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_csv(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {key: np.array([float(r[key]) for r in rows]) for key in (rows[0].keys() if rows else [])}


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('runs', nargs='+', help='run directories (with episodes.csv and steps.csv)')
    parser.add_argument('--out', default='training_curves.png')
    parser.add_argument('--window', type=int, default=10, help='episodes in the moving average')
    args = parser.parse_args()
    fig, (ax_cubes, ax_loss) = plt.subplots(1, 2, figsize=(12, 4.5))
    for run in args.runs:
        run = pathlib.Path(run)
        label = run.name
        episodes = read_csv(run / 'episodes.csv')
        if episodes and 'lost' in episodes:  # episodes cut short by a lost server are not results
            episodes = {key: values[episodes['lost'] == 0] for key, values in episodes.items()}
        if episodes:
            t, cubes = episodes['timestep'], episodes['cubes']
            ax_cubes.plot(t, cubes, '.', alpha=0.3, label='{} (episodes)'.format(label))
            if len(cubes) >= args.window:
                kernel = np.ones(args.window) / args.window
                ax_cubes.plot(t[args.window - 1:], np.convolve(cubes, kernel, mode='valid'),
                              label='{} ({}-episode mean)'.format(label, args.window))
        steps = read_csv(run / 'steps.csv')
        if steps:
            ax_loss.plot(steps['timestep'], steps['loss'], label=label)
    ax_cubes.set_xlabel('transitions')
    ax_cubes.set_ylabel('cubes per episode')
    ax_loss.set_xlabel('transitions')
    ax_loss.set_ylabel('loss (mean per log interval)')
    for ax in (ax_cubes, ax_loss):
        if ax.get_legend_handles_labels()[0]:  # a short run may have nothing to label yet
            ax.legend(fontsize=8)
        else:
            ax.text(0.5, 0.5, 'no data yet', ha='center', va='center', transform=ax.transAxes, color='gray')
    if any(line.get_ydata().size and (line.get_ydata() > 0).any() for line in ax_loss.get_lines()):
        ax_loss.set_yscale('log')
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print('wrote ' + args.out)


if __name__ == '__main__':
    main()
