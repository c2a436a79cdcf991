#!/usr/bin/python3
"""Our simulation against the authors', side by side on this machine.

  /usr/bin/python3 scripts/fidelity/compare.py --anchor ~/sam-anchor [--rooms SmallEmpty,...]
      [--n 3000] [--seeds 1] [--layouts 20] [--actions 30] [--turn-actions 20] [--core N] [--out fidelity-out]
      [--reuse]

--anchor is a folder where ../shared/anchor/build.sh built the authors' environment (their
environment.py, unmodified, with pybullet from the bullet3 sources). Two comparisons, each run
for every room, the authors' side through authors_env.py and ours through sam_fidelity_probe:

1. Trajectories: the authors' environment plays --actions uniformly random actions in each of
   --layouts layouts (straight-line movement, so that the plan does not depend on what the robot
   has mapped); before every action their scene (obstacles, robot and cube poses) is recorded,
   and ours plays the same action from exactly that scene: one world a layout, a case after the
   first moving its bodies to the case's poses (sam_fidelity_probe cases --keep-world), so that
   the contact points of the action before carry over as in their run. Per action: the
   difference of the robot's end pose and of the physics steps taken. Their environment then
   replays its own cases from the recorded poses alone in the same way (authors_env.py replay):
   the floor of the test. Ours is also run with a new world for every case, for comparison. Then
   the step times of both sides on the same actions played in sequence from each layout's first
   scene (ours with --free-run, theirs recording its cases again, which must come out the same),
   the two sides in turns (below; marked where --reuse kept the authors' timed file, so that
   their times are not from this run).
2. Statistics: --n uniformly random actions with each room's paper config on each side (their
   layouts and ours are drawn independently), for each of --seeds seeds; the table of
   fidelity_records.summarize() over the pooled records of each side, and with several seeds the
   spread of each figure between seeds (a rare event's rate moves by more than 10% between them),
   and each event rate's difference in standard errors of the difference. Ours is run a second
   time alone, and its records must come out the same (determinism from a seed).

Both sides are timed in turns of --turn-actions actions (interleave.py: each run waits, blocked on
a read, while the other plays), so that a slow spell of the machine meets both alike; --core pins
both to one core. The CPU time of a step is its process's, on both sides.

Prints Markdown (the tables that go into docs/SIMULATION.md) and writes every record under --out.
--reuse keeps record files that already exist there (the authors' side is slow: ~0.1 s a step).
"""
import argparse
import itertools
import json
import math
import os
import statistics
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import fidelity_records  # noqa: E402
import interleave  # noqa: E402

ROOMS = ['SmallEmpty', 'SmallColumns', 'LargeColumns', 'LargeDivider']
# The thresholds the comparison passes or fails on.
POSE_TOLERANCE_M = 0.003
HEADING_TOLERANCE_RAD = math.radians(1)
PHYSICS_STEPS_TOLERANCE = 0.10
STATISTIC_TOLERANCE = 0.10
NO_CUBE_CONTACT_M = 1e-4  # an action moved no cube by more than this in the authors' run


def run_to_file(command, path, reuse):
    """Runs command with its output in path; returns False where --reuse kept an earlier file."""
    if reuse and path.exists() and path.stat().st_size > 0:
        return False
    tmp = path.with_suffix('.partial')
    with open(tmp, 'w') as out:
        result = subprocess.run(command, stdout=out, stderr=subprocess.PIPE, text=True)
    if result.returncode != 0:
        sys.exit(f'compare.py: {" ".join(map(str, command))} failed ({result.returncode}):\n{result.stderr[-2000:]}')
    os.replace(tmp, path)
    return True


def read_records(path):
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


def pinned(command, core):
    return (['taskset', '-c', str(core)] if core is not None else []) + [str(c) for c in command]


def run_in_turns(sides, turn_actions, core):
    """Runs each (name, command, path) of `sides` paced (--paced), in turns of turn_actions actions
    (interleave.py), and writes each one's records to its path. Returns the schedule."""
    runs = [interleave.PacedRun(name, pinned(list(command) + ['--paced'], core)) for name, command, _ in sides]
    schedule = interleave.interleave(runs, turn_actions)
    for run, (_, _, path) in zip(runs, sides):
        tmp = path.with_suffix('.partial')
        with open(tmp, 'w') as f:
            f.writelines(json.dumps(record) + '\n' for record in run.records)
        os.replace(tmp, path)
    return schedule


def require_same_records(path, reference_path, who):
    """Stops the harness where two runs of the same actions differ in more than their times."""
    if [without_times(r) for r in read_records(path)] != [without_times(r) for r in read_records(reference_path)]:
        raise SystemExit(f'{path} differs from {reference_path} in more than its times: {who} simulation is not '
                         f'deterministic from a seed, or --reuse kept a file recorded with other arguments')


def our_scene(authors_scene):
    pose = lambda x, y, h: {'x_m': x, 'y_m': y, 'heading_rad': h}  # noqa: E731
    obstacles = []
    for item in authors_scene['obstacles']:
        obstacle = dict(pose(item['x_m'], item['y_m'], item['heading_rad']), kind=item['kind'])
        if item['kind'] == 'box':
            obstacle.update(length_m=item['length_m'], width_m=item['width_m'])
        obstacles.append(obstacle)
    return {'room_length_m': authors_scene['room_length_m'], 'room_width_m': authors_scene['room_width_m'],
            'obstacles': obstacles, 'robot': pose(*authors_scene['robot']),
            'cubes': [pose(c[1], c[2], c[4]) for c in authors_scene['cubes']]}


def compare_trajectories(authors, ours, reference=None):
    """One row per case of the authors' run: ours against theirs, or against `reference` (records
    of the same cases, such as their replay); "no cube contact" is always read from their run."""
    by_key = {(r['layout'], r['index']): r for r in ours}
    reference_by_key = {(r['layout'], r['index']): r for r in reference} if reference is not None else None
    rows = []
    for run in authors:
        key = (run['layout'], run['index'])
        theirs = reference_by_key[key] if reference_by_key is not None else run
        mine = by_key[key]
        (x0, y0, h0), (x1, y1, h1) = theirs['robot_after'], mine['robot_after']
        rows.append({
            'position_error_m': math.hypot(x1 - x0, y1 - y0),
            'heading_error_rad': abs(math.remainder(h1 - h0, 2 * math.pi)),
            'physics_steps': (theirs['physics_steps'], mine['physics_steps']),
            'no_cube_contact': run['cube_displacement_m'] < NO_CUBE_CONTACT_M,
            'collision': (theirs['collision'], mine['collision']),
        })
    return rows


def pose_within(row):
    return row['position_error_m'] <= POSE_TOLERANCE_M and row['heading_error_rad'] <= HEADING_TOLERANCE_RAD


def cases_outside(rows):
    """The positions of the rows with no cube contact whose end pose is outside the tolerance."""
    return {i for i, row in enumerate(rows) if row['no_cube_contact'] and not pose_within(row)}


TURN_PER_PHYSICS_STEP_RAD = math.radians(3)  # their robot's turn in one physics step
WALL_START_M = 0.09  # the robot's centre this near a wall line (its bounding radius is 6.4 cm)


def miss_kinds(rows, authors):
    """The no-contact actions outside tolerance, by kind: a turn that stopped one physics step apart
    (the heading off by one step's 3 degrees, the position within tolerance), a start at a wall
    (the robot's centre within WALL_START_M of a wall line), or another."""
    kinds = {'one_step_turn': 0, 'wall_start': 0, 'other': 0}
    for i in cases_outside(rows):
        row, scene = rows[i], authors[i]['scene']
        x, y, _ = scene['robot']
        wall_gap_m = min(scene['room_length_m'] / 2 - abs(x), scene['room_width_m'] / 2 - abs(y))
        one_step = abs(row['heading_error_rad'] - TURN_PER_PHYSICS_STEP_RAD) < math.radians(0.5)
        if one_step and row['position_error_m'] <= POSE_TOLERANCE_M:
            kinds['one_step_turn'] += 1
        elif wall_gap_m < WALL_START_M:
            kinds['wall_start'] += 1
        else:
            kinds['other'] += 1
    return kinds


def trajectory_summary(rows):
    free = [r for r in rows if r['no_cube_contact']]

    def steps_within(r):
        theirs, mine = r['physics_steps']
        return abs(mine - theirs) <= PHYSICS_STEPS_TOLERANCE * theirs

    return {
        'actions': len(rows),
        'no_cube_contact': len(free),
        'pose_within': sum(map(pose_within, free)) / max(1, len(free)),
        'steps_within': sum(map(steps_within, free)) / max(1, len(free)),
        'median_position_error_mm_free': 1000 * statistics.median(r['position_error_m'] for r in free) if free else float('nan'),
        'p90_position_error_mm_free': 1000 * fidelity_records.percentile([r['position_error_m'] for r in free], 90),
        'median_position_error_mm_all': 1000 * statistics.median(r['position_error_m'] for r in rows),
        'median_heading_error_deg_all': math.degrees(statistics.median(r['heading_error_rad'] for r in rows)),
        'collision_agreement': sum(a == b for a, b in (r['collision'] for r in rows)) / len(rows),
    }


def speed_summary(authors, ours):
    """Step times on the same cases: each side played the same actions in the same sequence from the
    same layouts; the physics steps of each say how close the work was."""
    by_key = {(r['layout'], r['index']): r for r in ours}
    pairs = [(by_key[(r['layout'], r['index'])], r) for r in authors]
    mine_cpu = [m['step_cpu_ms'] for m, _ in pairs]
    their_cpu = [t['step_cpu_ms'] for _, t in pairs]
    return {
        'cases': len(pairs),
        'physics_steps': (sum(m['physics_steps'] for m, _ in pairs), sum(t['physics_steps'] for _, t in pairs)),
        'median_step_cpu_ms': (statistics.median(mine_cpu), statistics.median(their_cpu)),
        'median_step_ms': (statistics.median(m['step_ms'] for m, _ in pairs),
                           statistics.median(t['step_ms'] for _, t in pairs)),
        'speedup_total_cpu': sum(their_cpu) / sum(mine_cpu),
        'speedup_median_cpu': statistics.median(their_cpu) / statistics.median(mine_cpu),
    }


TIME_FIELDS = ('step_ms', 'step_cpu_ms', 'phase_ms')


def without_times(record):
    return {key: value for key, value in record.items() if key not in TIME_FIELDS}


SPEED_BLOCK_ACTIONS = 500


def block_speedups(ours, theirs, block=SPEED_BLOCK_ACTIONS):
    """The ratio of the median CPU steps, theirs over ours, in each block of `block` actions of two
    runs played in turns: the k-th blocks of both sides ran in the same minutes, so the spread of
    these ratios is what the machine's spells do to a same-run figure. A last, shorter block counts
    if it has at least half as many actions."""
    ratios = []
    for start in range(0, min(len(ours), len(theirs)), block):
        mine, their = ours[start:start + block], theirs[start:start + block]
        if min(len(mine), len(their)) * 2 < block:
            break
        ratios.append(fidelity_records.percentile([r['step_cpu_ms'] for r in their], 50) /
                      fidelity_records.percentile([r['step_cpu_ms'] for r in mine], 50))
    return ratios


def ratio_ok(ours, theirs):
    return theirs != 0 and abs(ours - theirs) <= STATISTIC_TOLERANCE * abs(theirs)


def figure_agrees(key, ours, theirs):
    """Issue #8's test of one figure: within 10% of theirs; cubes per 100 steps within two of
    their standard errors."""
    if key == 'cubes_per_100_steps':
        return abs(ours[key] - theirs[key]) <= 2 * theirs['cubes_per_100_steps_se']
    return ratio_ok(ours[key], theirs[key])


EVENT_RATES = [('collision rate', 'collision_rate'), ('cubes delivered per 100 steps', 'cubes_per_100_steps'),
               ('non-movement rate', 'nonmovement_rate')]


def difference_z(key, ours, theirs):
    """(ours - theirs) in standard errors of the difference, for an event rate, each side's standard
    error taken with its episodes as clusters (fidelity_records.per_action_se_by_episode): the events
    of an episode are not independent of each other, its episodes are."""
    spread = math.hypot(ours[key + '_se_episodes'], theirs[key + '_se_episodes'])
    return (ours[key] - theirs[key]) / spread if spread > 0 else float('nan')


def print_floor(floors):
    print('\n### The floor of the test: their environment replaying its own cases from the scenes\n')
    print('Their environment plays each case again from the recorded poses alone (authors_env.py replay), as '
          'ours does: x, y and heading, without heights, tilts or velocities, one world a layout. Actions with '
          'no cube contact in their run. The last column is ours with a new world for every case (no contact '
          'points carried over from the action before).\n')
    print('| room | their replay against their run: end pose / physics steps within tolerance | '
          'median / p90 position error | ours against their replay: end pose / physics steps within tolerance | '
          'median / p90 position error | end pose outside tolerance, against their run: ours / their replay / both | '
          'ours, a new world each case, against their run: end pose / physics steps within tolerance (outside) |')
    print('| --- | --- | --- | --- | --- | --- | --- |')
    for room, floor in floors.items():
        ours_outside, replay_outside, both, new_world_outside = floor['outside']
        cells = []
        for s in (floor['replay'], floor['ours_against_replay']):
            cells.append(f"{100 * s['pose_within']:.1f}% / {100 * s['steps_within']:.1f}%")
            cells.append(f"{s['median_position_error_mm_free']:.2f} / {s['p90_position_error_mm_free']:.2f} mm")
        cells.append(f'{ours_outside} / {replay_outside} / {both}')
        new_world = floor['new_world']
        cells.append(f"{100 * new_world['pose_within']:.1f}% / {100 * new_world['steps_within']:.1f}% "
                     f"({new_world_outside})")
        print(f'| {room} | ' + ' | '.join(cells) + ' |', flush=True)
    print(f'\nThe actions outside tolerance by kind, ours / their replay (against their run): a turn stopped one '
          f'physics step ({math.degrees(TURN_PER_PHYSICS_STEP_RAD):g} degrees) apart; a start with the robot\'s '
          f'centre within {100 * WALL_START_M:g} cm of a wall line; another.\n')
    print('| room | one-step turn | start at a wall | other |')
    print('| --- | --- | --- | --- |')
    for room, floor in floors.items():
        mine, theirs = floor['kinds']
        print(f'| {room} | ' + ' | '.join(f'{mine[k]} / {theirs[k]}' for k in ('one_step_turn', 'wall_start', 'other'))
              + ' |')


def print_speed(speeds):
    print('\n## Step time on the same action sequences, side by side\n')
    print('Each side played the actions of the trajectory cases in sequence, from each layout\'s first scene, '
          'straight-line movement (no shortest paths, unlike the statistics below): the same work but for where '
          'the runs drift apart (the physics steps of each). The two sides played in turns (interleave.py); the CPU '
          'time of a step is its process\'s on both sides.\n')
    print('| room | actions | physics steps, ours / authors\' | median step, CPU: ours / authors\' | '
          'median step, wall: ours / authors\' | speed-up, total CPU | speed-up, median CPU | '
          'speed-up, median wall | both sides timed in turns in this run |')
    print('| --- | --- | --- | --- | --- | --- | --- | --- | --- |')
    for room, (s, authors_ran) in speeds.items():
        same_run = 'yes' if authors_ran else "no: --reuse kept the authors' records"
        (mine_cpu, their_cpu), (mine_wall, their_wall) = s['median_step_cpu_ms'], s['median_step_ms']
        print(f"| {room} | {s['cases']} | {s['physics_steps'][0]} / {s['physics_steps'][1]} | "
              f"{mine_cpu:.2f} / {their_cpu:.1f} ms | "
              f"{mine_wall:.2f} / {their_wall:.1f} ms | {s['speedup_total_cpu']:.1f}x | "
              f"{s['speedup_median_cpu']:.1f}x | {their_wall / mine_wall:.1f}x | {same_run} |", flush=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--anchor', required=True)
    parser.add_argument('--rooms', default=','.join(ROOMS))
    parser.add_argument('--n', type=int, default=3000)
    parser.add_argument('--layouts', type=int, default=20)
    parser.add_argument('--actions', type=int, default=30)
    parser.add_argument('--seed', type=int, default=0)
    parser.add_argument('--seeds', type=int, default=1,
                        help='statistics: pool the records of this many seeds (--seed, --seed + 1, ...) on each side')
    parser.add_argument('--probe', default=str(HERE.parent.parent / 'build' / 'server' / 'tools' / 'sam_fidelity_probe'))
    parser.add_argument('--out', default='fidelity-out')
    parser.add_argument('--reuse', action='store_true')
    parser.add_argument('--turn-actions', type=int, default=20,
                        help='actions each side plays in a turn while the other waits (default 20)')
    parser.add_argument('--core', type=int, help='pin both sides to this core (taskset)')
    parser.add_argument('--skip-statistics', action='store_true')
    args = parser.parse_args()
    rooms = args.rooms.split(',')
    unknown = [room for room in rooms if room not in ROOMS]
    if unknown:
        parser.error(f'--rooms: {unknown} unknown; the rooms are {ROOMS}')
    if args.turn_actions < 1:
        parser.error(f'--turn-actions {args.turn_actions}: at least 1')
    if args.core is not None and not 0 <= args.core < os.cpu_count():
        parser.error(f'--core {args.core}: this machine has cores 0-{os.cpu_count() - 1}')
    if not Path(args.probe).exists():
        parser.error(f'--probe {args.probe} does not exist; build it (ninja -C build sam_fidelity_probe)')
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    authors_env = [sys.executable, str(HERE / 'authors_env.py'), '--anchor', args.anchor]

    print('## Trajectories: the same scene and action on both sides\n')
    print(f'{args.layouts} layouts x {args.actions} random actions per room, straight-line movement. Ours plays '
          f'each case from its scene\'s poses in one world a layout (sam_fidelity_probe cases --keep-world). '
          f'"No cube contact": the action moved no cube in the authors\' run. Tolerances: '
          f'{1000 * POSE_TOLERANCE_M:g} mm and {math.degrees(HEADING_TOLERANCE_RAD):g} degree, physics steps within '
          f'{100 * PHYSICS_STEPS_TOLERANCE:g}%.\n')
    print('| room | actions (no cube contact) | end pose within tolerance | physics steps within 10% | '
          'median / p90 position error, no contact | median position / heading error, all | same collision flag |')
    print('| --- | --- | --- | --- | --- | --- | --- |')
    speeds = {}  # room -> (speed_summary, the authors' side ran in this run)
    floors = {}  # room -> (their replay against their run, ours against their replay)
    for room in rooms:
        authors_path = out / f'authors_cases_{room}.jsonl'
        authors_cases = authors_env + ['cases', '--env', room, '--layouts', str(args.layouts), '--actions',
                                       str(args.actions), '--seed', str(args.seed), '--straight']
        run_to_file(authors_cases, authors_path, args.reuse)
        authors = read_records(authors_path)
        cases_path = out / f'our_cases_input_{room}.jsonl'
        with open(cases_path, 'w') as f:
            for record in authors:
                f.write(json.dumps({'env': room, 'layout': record['layout'], 'index': record['index'],
                                    'action': record['action'], 'scene': our_scene(record['scene']),
                                    'cube_ids': [int(cube[0]) for cube in record['scene']['cubes']]}) + '\n')
        # Ours plays a layout's cases in one world, as their replay does; and, for the floor table,
        # again with a new world for every case.
        ours_path = out / f'our_cases_kept_world_{room}.jsonl'
        run_to_file([args.probe, 'cases', '--cases', str(cases_path), '--straight', '--keep-world'], ours_path, False)
        ours = read_records(ours_path)
        new_world_path = out / f'our_cases_{room}.jsonl'
        run_to_file([args.probe, 'cases', '--cases', str(cases_path), '--straight'], new_world_path, False)
        new_world_rows = compare_trajectories(authors, read_records(new_world_path))
        # For the step times, ours plays each layout's actions in sequence, as theirs did (their run
        # never loads a scene; ours would build a new world for every case), in turns with theirs
        # recording the same cases again.
        free_run_path = out / f'our_cases_free_run_{room}.jsonl'
        our_free_run = [args.probe, 'cases', '--cases', str(cases_path), '--straight', '--free-run']
        timed_path = out / f'authors_cases_timed_{room}.jsonl'
        same_run = not (args.reuse and timed_path.exists() and timed_path.stat().st_size > 0)
        if same_run:
            run_in_turns([('ours', our_free_run, free_run_path), ('authors', authors_cases, timed_path)],
                         args.turn_actions, args.core)
            require_same_records(timed_path, authors_path, "the authors'")
        else:
            run_to_file(pinned(our_free_run, args.core), free_run_path, False)
        speeds[room] = (speed_summary(read_records(timed_path), read_records(free_run_path)), same_run)
        replay_path = out / f'authors_replay_{room}.jsonl'
        run_to_file(authors_env + ['replay', '--cases', str(authors_path), '--seed', str(args.seed), '--straight'],
                    replay_path, args.reuse)
        replay = read_records(replay_path)
        replay_rows, our_rows = compare_trajectories(authors, replay), compare_trajectories(authors, ours)
        floors[room] = {
            'replay': trajectory_summary(replay_rows),
            'ours_against_replay': trajectory_summary(compare_trajectories(authors, ours, reference=replay)),
            'new_world': trajectory_summary(new_world_rows),
            'outside': (len(cases_outside(our_rows)), len(cases_outside(replay_rows)),
                        len(cases_outside(our_rows) & cases_outside(replay_rows)), len(cases_outside(new_world_rows))),
            'kinds': (miss_kinds(our_rows, authors), miss_kinds(replay_rows, authors)),
        }
        s = trajectory_summary(our_rows)
        print(f"| {room} | {s['actions']} ({s['no_cube_contact']}) | {100 * s['pose_within']:.1f}% | "
              f"{100 * s['steps_within']:.1f}% | {s['median_position_error_mm_free']:.2f} / "
              f"{s['p90_position_error_mm_free']:.2f} mm | {s['median_position_error_mm_all']:.2f} mm / "
              f"{s['median_heading_error_deg_all']:.2f} deg | {100 * s['collision_agreement']:.1f}% |", flush=True)
    print_floor(floors)
    print_speed(speeds)
    if args.skip_statistics:
        return

    seeds = list(range(args.seed, args.seed + args.seeds))
    print(f'\n## Statistics: {args.n} uniformly random actions per room and seed, paper configs, '
          f'{len(seeds)} seed(s) pooled on each side\n')
    summaries = {}
    reused = []  # the authors' record files kept from an earlier run
    per_seed = {}  # room -> (our summaries, their summaries), one per seed
    blocks = {}  # room -> block_speedups over the seeds run in turns
    for room in rooms:
        pooled_ours, pooled_theirs = [], []
        per_seed[room] = ([], [])
        blocks[room] = []
        for seed in seeds:
            our_command = [args.probe, 'random', '--env', room, '--n', str(args.n), '--seed', str(seed)]
            our_path = out / f'our_random_{room}_seed{seed}.jsonl'
            authors_path = out / f'authors_random_{room}_seed{seed}.jsonl'
            authors_command = authors_env + ['random', '--env', room, '--n', str(args.n), '--seed', str(seed)]
            if args.reuse and authors_path.exists() and authors_path.stat().st_size > 0:
                reused.append(authors_path.name)
                run_to_file(pinned(our_command, args.core), our_path, False)
            else:
                run_in_turns([('ours', our_command, our_path), ('authors', authors_command, authors_path)],
                             args.turn_actions, args.core)
            again_path = out / f'our_random_{room}_seed{seed}_again.jsonl'
            run_to_file(pinned(our_command, args.core), again_path, False)
            require_same_records(again_path, our_path, 'our')
            ours, theirs = read_records(our_path), read_records(authors_path)
            if authors_path.name not in reused:
                blocks[room] += block_speedups(ours, theirs)
            pooled_ours += ours
            pooled_theirs += theirs
            per_seed[room][0].append(fidelity_records.summarize(ours))
            per_seed[room][1].append(fidelity_records.summarize(theirs))
        summaries[room] = (fidelity_records.summarize(pooled_ours), fidelity_records.summarize(pooled_theirs))
    rows = [
        ('collision rate', 'collision_rate', '{:.3f}'),
        ('distance per step without collision (m)', 'distance_per_free_step_m', '{:.3f}'),
        ('physics steps per action, mean', 'physics_steps_mean', '{:.0f}'),
        ('physics steps per action, median', 'physics_steps_median', '{:.0f}'),
        ('physics steps per action, p90', 'physics_steps_p90', '{:.0f}'),
        ('cube displacement per step (m)', 'cube_displacement_per_step_m', '{:.4f}'),
        ('cubes delivered per 100 steps', 'cubes_per_100_steps', '{:.2f}'),
        ('non-movement rate', 'nonmovement_rate', '{:.3f}'),
        ('median step, wall (ms)', 'median_step_ms', '{:.2f}'),
        ('median step, CPU (ms)', 'median_step_cpu_ms', '{:.2f}'),
    ]
    print('| ours / authors\' | ' + ' | '.join(rooms) + ' |')
    print('| --- |' + ' --- |' * len(rooms))
    failures = []
    for label, key, fmt in rows:
        cells = []
        for room in rooms:
            ours, theirs = summaries[room]
            cell = f'{fmt.format(ours[key])} / {fmt.format(theirs[key])}'
            ok = key.startswith('median_step') or figure_agrees(key, ours, theirs)
            if not ok:
                cell += ' **x**'
                failures.append(f'{room} {label}')
            cells.append(cell)
        print(f'| {label} | ' + ' | '.join(cells) + ' |')
    for label, field in (('CPU', 'median_step_cpu_ms'), ('wall', 'median_step_ms')):
        speedups = ' | '.join(f'{summaries[r][1][field] / summaries[r][0][field]:.1f}x' for r in rooms)
        print(f'| speed-up of the median step ({label}) | {speedups} |')
    cells = [f'{min(blocks[r]):.1f}-{max(blocks[r]):.1f}x ({len(blocks[r])})' if blocks[r] else 'not in turns'
             for r in rooms]
    print(f'| speed-up of the median CPU step in each block of {SPEED_BLOCK_ACTIONS} actions played at the same '
          f'time: lowest-highest (blocks) | ' + ' | '.join(cells) + ' |')
    print(f'\nBoth sides played in turns of {args.turn_actions} actions (interleave.py), '
          + (f'pinned to core {args.core}' if args.core is not None else 'not pinned')
          + '; ours was run again alone and its records came out the same.')
    if reused:
        print(f'\nThe authors\' step times above are not from this run: --reuse kept {", ".join(reused)}. '
              'The same-run speed-up is the table of step times on the same action sequences.')
    print('\n**x**: outside ±10% of the authors\' figure (cubes per 100 steps: outside two standard errors).')
    print('Failures: ' + (', '.join(failures) if failures else 'none'))
    print('\nThe event rates\' difference in standard errors of the difference, (ours - authors\') / SE, with '
          'each side\'s episodes as independent clusters; under the same dynamics |z| > 2 happens about one time '
          'in 20:\n')
    print('| z | ' + ' | '.join(rooms) + ' |')
    print('| --- |' + ' --- |' * len(rooms))
    for label, key in EVENT_RATES:
        zs = [difference_z(key, *summaries[room]) for room in rooms]
        print(f'| {label} | ' + ' | '.join(f'{z:+.1f}' if math.isfinite(z) else 'no events' for z in zs) + ' |')
    if len(seeds) > 1:
        print(f'\n### Spread between seeds: lowest-highest of the {len(seeds)} seeds, ours / authors\'\n')
        print('| ours / authors\' | ' + ' | '.join(rooms) + ' |')
        print('| --- |' + ' --- |' * len(rooms))
        for label, key, fmt in rows:
            if key.startswith('median_step'):
                continue
            cells = []
            for room in rooms:
                sides = []
                for side in per_seed[room]:
                    values = [summary[key] for summary in side]
                    sides.append(f'{fmt.format(min(values))}-{fmt.format(max(values))}')
                cells.append(' / '.join(sides))
            print(f'| {label} | ' + ' | '.join(cells) + ' |')
        # The noise floor of the test: the authors' environment against itself, seed against seed.
        self_failures = []
        for room in rooms:
            theirs = per_seed[room][1]
            for a, b in itertools.combinations(range(len(seeds)), 2):
                for label, key, fmt in rows:
                    if key.startswith('median_step'):
                        continue
                    if not figure_agrees(key, theirs[a], theirs[b]):
                        self_failures.append(f'{room} {label} (seed {seeds[a]} {fmt.format(theirs[a][key])}, '
                                             f'seed {seeds[b]} {fmt.format(theirs[b][key])})')
        print('\nThe same test between the authors\' own seeds (each pair): ' +
              (f'{len(self_failures)} failures: ' + '; '.join(self_failures) if self_failures else 'no failures'))


if __name__ == '__main__':
    main()
