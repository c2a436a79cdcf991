#!/usr/bin/python3
"""The task side by side with the authors' environment: the state and the reward (docs/SIMULATION.md,
"State and reward, side by side").

  /usr/bin/python3 scripts/fidelity/compare_task.py --anchor ~/sam-anchor [--rooms SmallEmpty,...]
      [--layouts 10] [--actions 30] [--seed 0] [--out fidelity-task] [--reuse] [--probe PATH]

--anchor is a folder where ../shared/anchor/build.sh built the authors' environment. For each room,
with its paper config on both sides:

1. Their environment (authors_env.py task) plays --actions uniformly random actions in each of
   --layouts layouts. Before every action their maps are cleared and one view is taken from the
   current poses, so that the state and the plan depend only on the scene (the state after a reset
   depends on everything seen since). Recorded: the scene, that state, the step's reward, ministeps
   and cubes, every cube's partial-reward distance before and after as their step computed it, the
   poses of every view their step took (every 250 physics steps and at the end) and the state after.
2. Ours (sam_fidelity_probe task) loads each scene with a new map (one view): the state and every
   cube's distance are compared on the same poses. Then it plays the same action, with its own
   physics: the state after, the reward, ministeps and cubes are compared; they differ also because
   the two physics drift apart. To tell the state and reward code from the physics, ours is also
   given their outcome: from the scene again, every cube at their final pose (our distances, our
   receptacle and out-of-play tests, our penalties from their collision flag, completed distance and
   turn), and their step's views replayed at their poses (our maps, our state).
3. Where the scene's state differs, from what: their side also writes their maps sampled with our
   crop (ours samples the map under each pixel's robot-frame offset; theirs crops at the robot's
   pixel and rotates with scipy), and those maps with the overhead map rebuilt so that the highest
   point of each pixel wins (as ours does; their code writes the lowest last). The crop's share is
   theirs against their maps with our crop; the maps' share (rendering, overhead rule, configuration
   space) is their maps with our crop against ours.

A pixel differs: in the overhead map and the robot channel, any difference of class; in a distance
channel, by more than 0.01. Channels are matched by name (their order puts the distance to the
receptacle before the distance from the robot). Prints the Markdown tables, and writes every record
and state under --out (--reuse keeps record files that exist there).
"""
import argparse
import json
import math
import statistics
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import compare  # noqa: E402
import fidelity_records  # noqa: E402

DISTANCE_CHANNEL_TOLERANCE = 0.01
EXACT_CHANNELS = ('overhead_map', 'robot')
MAP_SIZE_PX = 96
WORST_CASES = 3


def read_state(states, offset, channels):
    import numpy as np
    count = len(channels) * MAP_SIZE_PX * MAP_SIZE_PX
    array = np.frombuffer(states, dtype=np.float32, count=count, offset=offset)
    return {name: array[k * MAP_SIZE_PX ** 2:(k + 1) * MAP_SIZE_PX ** 2].reshape(MAP_SIZE_PX, MAP_SIZE_PX)
            for k, name in enumerate(channels)}


def differing_share(name, theirs, ours):
    import numpy as np
    if name in EXACT_CHANNELS:
        differ = theirs != ours
    else:
        differ = np.abs(theirs.astype(np.float64) - ours) > DISTANCE_CHANNEL_TOLERANCE
    return float(differ.mean())


def case_name(record):
    return f'{record["env"]} layout {record["layout"]} step {record["index"]} action {record["action"]}'


def our_task_input(authors):
    """The probe's input line for one of their task records."""
    scene = authors['scene']
    return {'env': authors['env'], 'layout': authors['layout'], 'index': authors['index'],
            'action': authors['action'], 'scene': compare.our_scene(scene),
            'cube_ids': [int(cube[0]) for cube in scene['cubes']], 'views': authors['views'],
            'cubes_final': authors['cubes_final'], 'authors_collision': authors['collision'],
            'authors_completed_distance_m': authors['distance_m'], 'authors_turn_rad': authors['turn_rad'],
            'cubes_after_count': len(authors['cubes_after'])}


class Differences:
    """|theirs - ours| of one quantity over cases, with the cases named."""

    def __init__(self):
        self.rows = []

    def add(self, theirs, ours, name):
        self.rows.append((abs(theirs - ours), name, theirs, ours))

    def summary(self, digits=4):
        if not self.rows:
            return 'none', 'none', 'none'
        values = [r[0] for r in self.rows]
        worst = sorted(self.rows, key=lambda r: -r[0])[:WORST_CASES]
        named = '; '.join(f'{name}: {theirs:.{digits}f} / {ours:.{digits}f}' for _, name, theirs, ours in worst
                          if _ > 0)
        return (f'{statistics.fmean(values):.{digits}f}', f'{fidelity_records.percentile(values, 99):.{digits}f}',
                named or 'none differ')


def compare_room(authors_records, authors_states, our_records, our_states):
    """Per channel the differing shares of each pair of states, and the reward differences."""
    by_key = {(r['layout'], r['index']): r for r in our_records}
    shares = {}  # (pair, channel) -> [share per state]
    rewards = {key: Differences() for key in ('distance_before', 'distance_reversed', 'distance_after', 'reward_own',
                                              'reward_at_poses', 'ministeps_own')}
    same_cubes = {'own': 0, 'at_poses': 0}
    same_nonmovement = 0
    for theirs in authors_records:
        ours = by_key[(theirs['layout'], theirs['index'])]
        name = case_name(theirs)
        variants = theirs['state_before_variants']
        pairs = {  # label: (their side: which file, offset, channels), (our side: the same)
            'scene': ('authors', theirs['state_before_offset'], 'ours', ours['state_before_offset']),
            'crop_only': ('authors', theirs['state_before_offset'], 'authors', variants['their_maps_our_crop_offset']),
            'maps_only': ('authors', variants['their_maps_our_crop_offset'], 'ours', ours['state_before_offset']),
            'maps_highest': ('authors', variants['highest_point_our_crop_offset'], 'ours',
                             ours['state_before_offset']),
            'after_own': ('authors', theirs['state_after_offset'], 'ours', ours['state_after_offset']),
            'after_at_poses': ('authors', theirs['state_after_offset'], 'ours',
                               ours['at_authors_poses']['state_after_offset']),
        }
        sides = {'authors': (authors_states, theirs['channels']), 'ours': (our_states, ours['channels'])}
        for pair, (first, first_offset, second, second_offset) in pairs.items():
            their_state = read_state(sides[first][0], first_offset, sides[first][1])
            our_state = read_state(sides[second][0], second_offset, sides[second][1])
            for channel, their_channel in their_state.items():
                if channel not in our_state:
                    raise SystemExit(f'{name}: their channel {channel} is not among ours {ours["channels"]}')
                shares.setdefault((pair, channel), []).append(
                    (differing_share(channel, their_channel, our_state[channel]), name))
        for cube, their_distance in theirs['cube_distances_before_m'].items():
            rewards['distance_before'].add(their_distance, ours['cube_distances_before_m'][cube], f'{name} cube {cube}')
        for cube, their_distance in theirs.get('cube_distances_receptacle_to_cube_m', {}).items():
            rewards['distance_reversed'].add(their_distance, ours['cube_distances_before_m'][cube], f'{name} cube {cube}')
        at_poses = ours['at_authors_poses']
        for cube, their_distance in theirs['cube_distances_after_m'].items():
            if cube in at_poses['cube_distances_after_m']:
                rewards['distance_after'].add(their_distance, at_poses['cube_distances_after_m'][cube],
                                              f'{name} cube {cube}')
        rewards['reward_own'].add(theirs['reward'], ours['reward'], name)
        rewards['reward_at_poses'].add(theirs['reward'], at_poses['reward'], name)
        rewards['ministeps_own'].add(theirs['ministeps'], ours['ministeps'], name)
        same_cubes['own'] += theirs['cubes'] == ours['cubes']
        same_cubes['at_poses'] += theirs['cubes'] == at_poses['cubes']
        same_nonmovement += theirs['nonmovement'] == at_poses['nonmovement']
    return {'shares': shares, 'rewards': rewards, 'same_cubes': same_cubes, 'same_nonmovement': same_nonmovement,
            'steps': len(authors_records)}


PAIRS = [('scene', 'the scene, a new map (one view), the same poses'),
         ('crop_only', 'the scene: theirs against their maps sampled by our crop'),
         ('maps_only', 'the scene: their maps sampled by our crop against ours'),
         ('maps_highest', 'the scene: the same, their overhead map with the highest point winning'),
         ('after_at_poses', 'after the action, ours at their poses (their views replayed)'),
         ('after_own', 'after the action, each side its own physics')]
REWARD_ROWS = [('distance_before', 'partial-reward distance of each cube, the scene (m)'),
               ('distance_reversed', 'the same, their path traced from the receptacle as ours is (m)'),
               ('distance_after', 'partial-reward distance of each cube at their final pose (m)'),
               ('reward_at_poses', 'step reward, ours at their poses'),
               ('reward_own', 'step reward, each side its own physics'),
               ('ministeps_own', 'ministeps, each side its own physics')]


def print_tables(results, channels):
    rooms = list(results)
    print('| share of pixels that differ: mean (worst state) | ' + ' | '.join(rooms) + ' |')
    print('| --- |' + ' --- |' * len(rooms))
    for pair, title in PAIRS:
        for channel in channels:
            cells = []
            for room in rooms:
                values = results[room]['shares'].get((pair, channel), [])
                if not values:
                    cells.append('n/a')
                    continue
                mean = statistics.fmean(v for v, _ in values)
                worst = max(v for v, _ in values)
                cells.append(f'{100 * mean:.2f}% ({100 * worst:.1f}%)')
            print(f'| {title}: {channel} | ' + ' | '.join(cells) + ' |')
    print()
    print('| |Δ|, theirs against ours | room | steps or cubes | mean | p99 | worst (theirs / ours) |')
    print('| --- | --- | --- | --- | --- | --- |')
    for key, title in REWARD_ROWS:
        for room in rooms:
            differences = results[room]['rewards'][key]
            mean, p99, worst = differences.summary()
            print(f'| {title} | {room} | {len(differences.rows)} | {mean} | {p99} | {worst} |')
    print()
    print('| same count | ' + ' | '.join(rooms) + ' |')
    print('| --- |' + ' --- |' * len(rooms))
    for label, key in [('cubes delivered, each side its own physics', 'own'),
                       ('cubes delivered, ours at their poses', 'at_poses')]:
        print(f'| {label} | ' + ' | '.join(
            f'{results[r]["same_cubes"][key]} of {results[r]["steps"]}' for r in rooms) + ' |')
    print('| non-movement flag, ours at their poses | ' + ' | '.join(
        f'{results[r]["same_nonmovement"]} of {results[r]["steps"]}' for r in rooms) + ' |')


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--anchor', required=True, help="folder where ../shared/anchor/build.sh built their environment")
    parser.add_argument('--rooms', default=','.join(compare.ROOMS))
    parser.add_argument('--layouts', type=int, default=10)
    parser.add_argument('--actions', type=int, default=30)
    parser.add_argument('--seed', type=int, default=0)
    parser.add_argument('--out', default='fidelity-task')
    parser.add_argument('--reuse', action='store_true', help='keep record files that already exist under --out')
    parser.add_argument('--probe', default=str(HERE.parent.parent / 'build' / 'server' / 'tools' / 'sam_fidelity_probe'))
    args = parser.parse_args()
    rooms = [room for room in args.rooms.split(',') if room]
    unknown = [room for room in rooms if room not in compare.ROOMS]
    if unknown:
        parser.error(f'--rooms: {unknown} unknown; rooms are {compare.ROOMS}')
    if not Path(args.probe).exists():
        parser.error(f'--probe {args.probe} does not exist; build it (cmake --build build --target sam_fidelity_probe)')
    if not (Path(args.anchor) / 'env' / 'environment.py').exists():
        parser.error(f'--anchor {args.anchor}: no env/environment.py there; build it with ../shared/anchor/build.sh')
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    results, channels = {}, []
    for room in rooms:
        authors_path, authors_states = out / f'authors_task_{room}.jsonl', out / f'authors_task_states_{room}.f32'
        compare.run_to_file(['/usr/bin/python3', str(HERE / 'authors_env.py'), '--anchor', args.anchor, 'task',
                             '--env', room, '--layouts', str(args.layouts), '--actions', str(args.actions),
                             '--seed', str(args.seed), '--states', str(authors_states)], authors_path, args.reuse)
        authors = compare.read_records(authors_path)
        input_path = out / f'our_task_input_{room}.jsonl'
        with open(input_path, 'w') as f:
            f.writelines(json.dumps(our_task_input(record)) + '\n' for record in authors)
        ours_path, our_states = out / f'our_task_{room}.jsonl', out / f'our_task_states_{room}.f32'
        compare.run_to_file([args.probe, 'task', '--cases', str(input_path), '--states', str(our_states)], ours_path,
                            False)
        results[room] = compare_room(authors, authors_states.read_bytes(), compare.read_records(ours_path),
                                     our_states.read_bytes())
        channels += [c for c in authors[0]['channels'] if c not in channels]
        print(f'{room}: {len(authors)} steps compared', file=sys.stderr)
    print(f'{sum(r["steps"] for r in results.values())} steps: {args.layouts} layouts x up to {args.actions} random '
          f'actions per room (seed {args.seed}), the rooms\' paper configs.\n')
    print_tables(results, channels)


if __name__ == '__main__':
    main()
