#!/usr/bin/python3
"""scripts/fidelity/compare.py's own arithmetic, on made-up records (the authors' side needs their
environment built, so the whole script is not run here): the speed-up on the same cases is the
ratio of the CPU totals, matched case by case, and of the median steps; the table says whether
both sides were timed in turns in the same run; issue #8's test of a figure (within 10%; cubes per 100 steps within two standard errors);
an event rate's difference in standard errors; trajectories against a reference such as their replay;
the floor table.
  compare_test.py"""
import contextlib
import io
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[3] / 'scripts' / 'fidelity'))
import compare  # noqa: E402


def case(layout, index, cpu_ms, wall_ms, physics_steps=100):
    return {'layout': layout, 'index': index, 'step_cpu_ms': cpu_ms, 'step_ms': wall_ms, 'physics_steps': physics_steps}


def main():
    # Ours listed in another order than theirs: pairs are matched by (layout, index).
    authors = [case(0, 0, 100.0, 110.0), case(0, 1, 300.0, 320.0), case(1, 0, 200.0, 205.0)]
    ours = [case(1, 0, 10.0, 11.0), case(0, 1, 20.0, 22.0), case(0, 0, 5.0, 6.0, physics_steps=90)]
    s = compare.speed_summary(authors, ours)
    assert s['cases'] == 3 and s['physics_steps'] == (290, 300), s
    assert s['median_step_cpu_ms'] == (10.0, 200.0), s
    assert s['median_step_ms'] == (11.0, 205.0), s
    assert abs(s['speedup_total_cpu'] - 600.0 / 35.0) < 1e-12, s
    assert abs(s['speedup_median_cpu'] - 20.0) < 1e-12, s

    try:
        compare.speed_summary(authors, ours[:2])
        raise AssertionError('a case missing on our side was not noticed')
    except KeyError:
        pass

    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        compare.print_speed({'SmallEmpty': (s, True), 'LargeColumns': (s, False)})
    lines = printed.getvalue().splitlines()
    small = next(line for line in lines if line.startswith('| SmallEmpty |'))
    large = next(line for line in lines if line.startswith('| LargeColumns |'))
    assert '| 3 | 290 / 300 | 10.00 / 200.0 ms |' in small and '| 17.1x | 20.0x | 18.6x | yes |' in small, small
    assert "no: --reuse kept the authors' records" in large, large

    theirs = {'collision_rate': 0.50, 'cubes_per_100_steps': 1.00, 'cubes_per_100_steps_se': 0.20}
    assert compare.figure_agrees('collision_rate', {'collision_rate': 0.549}, theirs)
    assert not compare.figure_agrees('collision_rate', {'collision_rate': 0.551}, theirs)
    assert compare.figure_agrees('cubes_per_100_steps', {'cubes_per_100_steps': 1.39}, theirs)
    assert not compare.figure_agrees('cubes_per_100_steps', {'cubes_per_100_steps': 1.41}, theirs)
    assert not compare.figure_agrees('collision_rate', {'collision_rate': 0.0}, {'collision_rate': 0.0})
    # The difference in standard errors of the difference, from each side's episode-clustered SE.
    ours_rates = {'nonmovement_rate': 0.016, 'nonmovement_rate_se_episodes': 0.0015}
    their_rates = {'nonmovement_rate': 0.014, 'nonmovement_rate_se_episodes': 0.0020}
    z = compare.difference_z('nonmovement_rate', ours_rates, their_rates)
    assert abs(z - 0.002 / 0.0025) < 1e-9, z
    assert abs(compare.difference_z('nonmovement_rate', their_rates, ours_rates) + 0.8) < 1e-9
    # Against a reference (their replay), the pose and steps are read from it; "no cube contact" from their run.
    def trajectory(x_m, steps, displacement_m=0.0):
        return {'layout': 0, 'index': 0, 'robot_after': [x_m, 0.0, 0.0], 'physics_steps': steps,
                'cube_displacement_m': displacement_m, 'collision': False}
    run, replay, mine = [trajectory(0.0, 100)], [trajectory(0.001, 104, 0.5)], [trajectory(0.003, 110, 0.5)]
    row = compare.compare_trajectories(run, mine, reference=replay)[0]
    assert abs(row['position_error_m'] - 0.002) < 1e-12 and row['physics_steps'] == (104, 110), row
    assert row['no_cube_contact'], row
    row = compare.compare_trajectories(run, mine)[0]
    assert abs(row['position_error_m'] - 0.003) < 1e-12 and row['physics_steps'] == (100, 110), row
    # 3 mm off is within the 3 mm tolerance; 3.1 mm is not; a case that moved a cube does not count.
    far = [trajectory(0.0031, 100)]
    assert compare.cases_outside(compare.compare_trajectories(run, mine)) == set()
    assert compare.cases_outside(compare.compare_trajectories(run, far)) == {0}
    assert compare.cases_outside(compare.compare_trajectories([trajectory(0.0, 100, 0.5)], far)) == set()

    # Kinds of miss: 3 degrees off with the position within tolerance is a one-step turn; a start 8 cm
    # from a wall line is a wall start; a start in the middle of the room is another.
    def scene_case(x_m, heading_rad, scene_x_m):
        record = trajectory(x_m, 100)
        record.update(robot_after=[x_m, 0.0, heading_rad],
                      scene={'room_length_m': 1.0, 'room_width_m': 0.5, 'robot': [scene_x_m, 0.0, 0.0]})
        return record
    runs = [scene_case(0.0, 0.0, 0.0), scene_case(0.0, 0.0, 0.42), scene_case(0.0, 0.0, 0.0)]
    runs = [dict(r, index=i) for i, r in enumerate(runs)]
    replays = [dict(scene_case(0.001, math.radians(3.1), 0.0), index=0),
               dict(scene_case(0.004, 0.0, 0.42), index=1), dict(scene_case(0.004, 0.0, 0.0), index=2)]
    kinds = compare.miss_kinds(compare.compare_trajectories(runs, replays), runs)
    assert kinds == {'one_step_turn': 1, 'wall_start': 1, 'other': 1}, kinds

    # The floor table: their replay, ours against it, the misses of each, and ours with a new world
    # for every case in the last column.
    def summary(pose_within, steps_within, median_mm=0.01, p90_mm=0.5):
        return {'pose_within': pose_within, 'steps_within': steps_within, 'median_position_error_mm_free': median_mm,
                'p90_position_error_mm_free': p90_mm}
    floor = {'replay': summary(0.929, 0.951), 'ours_against_replay': summary(0.951, 0.967, 0.02, 0.34),
             'new_world': summary(0.94, 0.956), 'outside': (11, 13, 9, 12), 'kinds': (kinds, kinds)}
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        compare.print_floor({'SmallEmpty': floor})
    rows = [line for line in printed.getvalue().splitlines() if line.startswith('| SmallEmpty |')]
    assert rows[0] == ('| SmallEmpty | 92.9% / 95.1% | 0.01 / 0.50 mm | 95.1% / 96.7% | 0.02 / 0.34 mm | 11 / 13 / 9 | '
                       '94.0% / 95.6% (12) |'), rows[0]
    assert rows[1] == '| SmallEmpty | 1 / 1 | 1 / 1 | 1 / 1 |', rows[1]
    # The speed-up block by block: theirs over ours, medians of each block; a last block under half
    # the size is left out.
    def steps(*cpu_ms):
        return [{'step_cpu_ms': c} for c in cpu_ms]
    ratios = compare.block_speedups(steps(1, 2, 3, 4, 10, 10, 1), steps(20, 40, 60, 100, 150, 150, 99), block=3)
    assert ratios == [20.0, 15.0], ratios
    assert compare.block_speedups(steps(1, 2, 3, 4, 6), steps(20, 40, 60, 100, 150), block=3) == [20.0, 25.0]
    # Two runs of the same actions are compared without their times (the determinism checks).
    def timed(cpu_ms):
        return {'action': 7, 'physics_steps': 100, 'step_ms': cpu_ms + 1.0, 'step_cpu_ms': cpu_ms,
                'phase_ms': {'physics': cpu_ms}}
    assert compare.without_times(timed(4.0)) == compare.without_times(timed(9.0)) == {'action': 7, 'physics_steps': 100}
    assert compare.without_times(timed(4.0)) != compare.without_times(dict(timed(4.0), physics_steps=101))
    print('compare test passed')


if __name__ == '__main__':
    main()
