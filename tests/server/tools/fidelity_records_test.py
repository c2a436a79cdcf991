#!/usr/bin/python3
"""scripts/fidelity/fidelity_records.py on our probe's own records: every record has the step
fields, --episode-actions K cuts the run into episodes of K actions, and wedged_starts counts the
episodes whose first actions all fail to move the robot, and a rate's standard error with episodes as clusters.
  fidelity_records_test.py PROBE"""
import json
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[3] / 'scripts' / 'fidelity'))
import fidelity_records  # noqa: E402


def record(episode, nonmovement):
    return {'episode': episode, 'nonmovement': nonmovement}


def main():
    probe = sys.argv[1]
    lines = subprocess.run([probe, 'random', '--env', 'SmallColumns', '--n', '12', '--seed', '3',
                            '--episode-actions', '3'], check=True, capture_output=True, text=True).stdout
    records = [json.loads(line) for line in lines.splitlines()]
    assert len(records) == 12, len(records)
    for r in records:
        fidelity_records.check_step_record(r)
    assert [r['episode'] for r in records] == [0, 0, 0, 1, 1, 1, 2, 2, 2, 3, 3, 3], [r['episode'] for r in records]
    wedged, episodes = fidelity_records.wedged_starts(records)
    assert episodes == 4 and 0 <= wedged <= 4, (wedged, episodes)
    summary = fidelity_records.summarize(records)
    assert summary['actions'] == 12 and 0 <= summary['nonmovement_rate'] <= 1, summary

    # Episode 0 never moves: wedged. Episode 1 moves once. Episode 2 is too short to judge.
    made_up = [record(0, True), record(0, True), record(0, True),
               record(1, True), record(1, False), record(1, True),
               record(2, True), record(2, True)]
    assert fidelity_records.wedged_starts(made_up) == (1, 2), fidelity_records.wedged_starts(made_up)
    assert fidelity_records.wedged_starts(made_up, actions=2) == (2, 3), fidelity_records.wedged_starts(made_up, 2)
    # Episodes as clusters: [1, 1], [0, 0], [1, 0] give sqrt(3 / 2 * 2) / 6; each action its own
    # episode gives the sample standard deviation over sqrt(n).
    flags = [{'episode': e, 'collision': c} for e, c in [(0, 1), (0, 1), (1, 0), (1, 0), (2, 1), (2, 0)]]
    se = fidelity_records.per_action_se_by_episode(flags, 'collision')
    assert abs(se - 3 ** 0.5 / 6) < 1e-12, se
    alone = [{'collision': r['collision']} for r in flags]
    se = fidelity_records.per_action_se_by_episode(alone, 'collision')
    assert abs(se - 1.8 ** 0.5 / 6) < 1e-12, se
    assert summary['nonmovement_rate_se_episodes'] >= 0 and summary['cubes_per_100_steps_se_episodes'] >= 0, summary
    print('fidelity records test passed')


if __name__ == '__main__':
    main()
