#!/usr/bin/python3
"""Runs the authors' environment (their environment.py, unmodified, with pybullet built from the
bullet3 sources: see ../shared/anchor or docs/SIMULATION.md) and writes one JSON line per action.

  authors_env.py --anchor DIR random --env SmallEmpty --n 3000 --seed 0 [--episode-actions K] > steps.jsonl
  authors_env.py --anchor DIR cases --env SmallEmpty --layouts 20 --actions 30 --seed 0 > cases.jsonl
  authors_env.py --anchor DIR replay --cases cases.jsonl --seed 0 --straight > replay.jsonl
  authors_env.py --anchor DIR task --env SmallEmpty --layouts 10 --actions 30 --seed 0 --states states.f32 > task.jsonl
  authors_env.py --anchor DIR policy --env SmallEmpty --model policy.pt --episodes 20 --seed 0 > episodes.jsonl
  --paced (random and cases): actions only as stdin grants them, for interleave.py's turns

`random`: uniformly random actions with the paper's config of the room; a record per action
(fidelity_records.py names the fields). `cases`: for each layout, the scene after their reset and
before every action (obstacles, robot and cube poses) is written with the action and what it did,
so that our simulation can replay each action from exactly the same state. `replay`: plays a
`cases` file again in their environment from the recorded poses alone, as ours does (the floor of
the trajectory test: what a scene of poses leaves out). `task`: the state and reward side by side
(compare_task.py): before every action the maps are cleared and one view is taken from the current
poses, so that the state and the plan depend only on the scene, which our side can load; then the
action is played with the room's paper config. Each record has the scene, that fresh state, the
step's reward, ministeps and cubes, every cube's partial-reward distance before and after as their
step computed it (and before, with their path's source and target swapped), the poses of every view the step took (the maps' updates every 250 physics steps
and the final one), and the state after the step; the states go to --states as float32 arrays.
`policy`: one of our trained TorchScript policies acting greedily in their environment on their state
(their channels reordered to ours), an episode per seed; a record per episode (cubes, steps,
distance, collisions, non-movements), to tell whether what we kept different in the state changes
what a trained policy delivers (compare_policy.py).

The simulation is only observed: pybullet.stepSimulation and getContactPoints are wrapped to
count physics steps and see the collision flag, and poses are read; nothing is changed (`replay` only
places bodies, through pybullet, as their own RealEnvironment.update_poses does; `task` also clears
their maps before an action and wraps three of their methods to read what they compute).
Everything pybullet prints goes to stderr; stdout carries only the JSON lines.
"""
import argparse
import json
import math
import os
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import fidelity_records  # noqa: E402
import interleave  # noqa: E402

CUBE_HALF_WIDTH_M = 0.022  # their environment.py's CUBE_WIDTH / 2
ENVS = {'SmallEmpty': 'small_empty', 'SmallColumns': 'small_columns', 'LargeColumns': 'large_columns',
        'LargeDivider': 'large_divider'}
# The keyword arguments the authors' utils.get_env_from_cfg passes from an experiment file.
KWARGS = ['room_length', 'room_width', 'num_cubes', 'obstacle_config', 'use_distance_to_receptacle_channel',
          'distance_to_receptacle_channel_scale', 'use_shortest_path_to_receptacle_channel',
          'use_shortest_path_channel', 'shortest_path_channel_scale', 'use_position_channel',
          'position_channel_scale', 'partial_rewards_scale', 'use_shortest_path_partial_rewards',
          'collision_penalty', 'nonmovement_penalty', 'use_shortest_path_movement', 'fixed_step_size',
          'use_steering_commands', 'steering_commands_num_turns', 'ministep_size', 'inactivity_cutoff',
          'random_seed']


def load_authors(anchor):
    for sub in ['env', 'spfa', 'build/examples/pybullet']:
        sys.path.insert(0, str(Path(anchor) / sub))
    sys.stdout.flush()
    out = os.fdopen(os.dup(1), 'w', buffering=1)
    os.dup2(2, 1)  # pybullet and the environment print to stdout
    import warnings
    warnings.filterwarnings('ignore')
    import yaml
    import pybullet
    import environment
    return out, yaml, pybullet, environment


class Observer:
    """Counts physics steps and sees the authors' collision flag, by wrapping pybullet calls."""

    def __init__(self, p):
        self.p = p
        self.env = None
        self.steps = 0
        self.hit = False
        self.step_original = p.stepSimulation
        self.contacts_original = p.getContactPoints
        p.stepSimulation = self._step
        p.getContactPoints = self._contacts

    def _step(self, *args, **kwargs):
        self.steps += 1
        return self.step_original(*args, **kwargs)

    def _contacts(self, *args, **kwargs):
        points = self.contacts_original(*args, **kwargs)
        if self.env is not None and points:
            ids = self.env.obstacle_ids + [self.env.robot_id]
            if any(point[2] in ids for point in points):
                self.hit = True
        return points


def heading_of(p, quaternion):
    return p.getEulerFromQuaternion(quaternion)[2]


def robot_pose(p, env):
    position, orientation = p.getBasePositionAndOrientation(env.robot_id)
    return [position[0], position[1], heading_of(p, orientation)]


def cube_poses(p, env):
    """Every cube still in play: [index, x, y, z, yaw]."""
    poses = []
    for index, cube_id in enumerate(env.cube_ids):
        if cube_id in env.removed_cube_ids_set:
            continue
        position, orientation = p.getBasePositionAndOrientation(cube_id)
        poses.append([index, position[0], position[1], position[2], heading_of(p, orientation)])
    return poses


def obstacles(p, env):
    """The static obstacles as our scene format names them (walls, columns and the divider are
    boxes; corners are the rounded-corner fillet of assets/corner.obj)."""
    result = []
    for obstacle_id in env.obstacle_ids:
        position, orientation = p.getBasePositionAndOrientation(obstacle_id)
        shape = p.getCollisionShapeData(obstacle_id, -1)[0]
        geometry = shape[2]
        item = {'x_m': position[0], 'y_m': position[1], 'heading_rad': heading_of(p, orientation)}
        if geometry == p.GEOM_BOX:
            item.update({'kind': 'box', 'length_m': shape[3][0], 'width_m': shape[3][1]})
        else:
            item.update({'kind': 'corner'})
        result.append(item)
    return result


def scene(p, env):
    return {'room_length_m': env.room_length, 'room_width_m': env.room_width, 'obstacles': obstacles(p, env),
            'robot': robot_pose(p, env), 'cubes': cube_poses(p, env)}


def make_env(environment, yaml, anchor, env_name, seed, **overrides):
    config_path = Path(anchor) / 'sam' / 'config' / 'experiments' / 'base' / (ENVS[env_name] + '.yml')
    with open(config_path) as f:
        config = yaml.safe_load(f)
    kwargs = {key: config[key] for key in KWARGS}
    kwargs['random_seed'] = seed
    kwargs.update(overrides)
    return environment.Environment(**kwargs)


def step_record(p, env, observer, action):
    """Steps once and returns the record fidelity_records.py reads (fidelity_records.STEP_FIELDS)."""
    before_robot = robot_pose(p, env)
    before_cubes = {c[0]: c for c in cube_poses(p, env)}
    before_distance = env.robot_cumulative_distance
    before_cubes_total = env.robot_cumulative_cubes
    observer.steps, observer.hit = 0, False
    cpu0, wall0 = time.process_time(), time.perf_counter()
    _, reward, done, info = env.step(action)
    wall_ms = 1000 * (time.perf_counter() - wall0)
    cpu_ms = 1000 * (time.process_time() - cpu0)
    after_robot = robot_pose(p, env)
    after_cubes = {c[0]: c for c in cube_poses(p, env)}
    distance = float(info['cumulative_distance'] - before_distance)
    turn = math.remainder(after_robot[2] - before_robot[2], 2 * math.pi)
    return {
        'action': action,
        'collision': bool(observer.hit),
        'distance_m': distance,
        'physics_steps': observer.steps,
        'cube_displacement_m': sum(math.hypot(after_cubes[i][1] - c[1], after_cubes[i][2] - c[2])
                                   for i, c in before_cubes.items() if i in after_cubes),
        'cubes': int(info['cumulative_cubes'] - before_cubes_total),
        'nonmovement': bool(distance < 0.005 and abs(turn) < math.radians(1)),
        'reward': float(reward),
        'done': bool(done),
        'step_ms': wall_ms,
        'step_cpu_ms': cpu_ms,
        'robot_after': after_robot,
    }



def run_random(args, out, yaml, p, environment, observer):
    import numpy as np
    overrides = {'use_shortest_path_movement': False} if args.straight else {}
    env = make_env(environment, yaml, args.anchor, args.env, args.seed, **overrides)
    observer.env = env
    rng = np.random.RandomState(args.seed)
    env.reset()
    episode, in_episode = 0, 0
    pacer = interleave.PacedSide(args.paced, out)
    for _ in range(args.n):
        if not pacer.grant():
            return
        record = step_record(p, env, observer, int(rng.randint(env.get_action_space())))
        record.update({'env': args.env, 'episode': episode})
        fidelity_records.check_step_record(record)
        out.write(json.dumps(record) + '\n')
        in_episode += 1
        if record['done'] or in_episode == args.episode_actions:
            env.reset()
            episode, in_episode = episode + 1, 0


def run_cases(args, out, yaml, p, environment, observer):
    import numpy as np
    rng = np.random.RandomState(args.seed)
    overrides = {}
    if args.straight:
        overrides['use_shortest_path_movement'] = False
    pacer = interleave.PacedSide(args.paced, out)
    for layout in range(args.layouts):
        env = make_env(environment, yaml, args.anchor, args.env, args.seed + layout, **overrides)
        observer.env = env
        env.reset()
        for index in range(args.actions):
            if not pacer.grant():
                env.close()
                return
            start = scene(p, env)
            record = step_record(p, env, observer, int(rng.randint(env.get_action_space())))
            record.update({'env': args.env, 'layout': layout, 'index': index, 'scene': start,
                           'cubes_after': cube_poses(p, env)})
            fidelity_records.check_step_record(record)
            out.write(json.dumps(record) + '\n')
            if record['done']:
                break
        env.close()  # the next Environment connects to pybullet again


def place_scene(p, env, start):
    """Puts the robot and the cubes at a recorded scene's poses, at rest, the way our
    Environment::ResetToScene starts: the robot on the floor (z = 0, as their reset places it), each
    cube resting on the floor, a cube the scene lacks removed as their _remove_cube removes one."""
    x, y, heading = start['robot']
    orientation = p.getQuaternionFromEuler([0, 0, heading])
    p.resetBasePositionAndOrientation(env.robot_id, [x, y, 0], orientation)
    p.resetBaseVelocity(env.robot_id, [0, 0, 0], [0, 0, 0])
    p.changeConstraint(env.robot_cid, jointChildPivot=[x, y, 0], jointChildFrameOrientation=orientation)
    in_play = {int(cube[0]): cube for cube in start['cubes']}
    for index, cube_id in enumerate(env.cube_ids):
        if index in in_play:
            _, cx, cy, _, cube_heading = in_play[index]
            p.resetBasePositionAndOrientation(cube_id, [cx, cy, CUBE_HALF_WIDTH_M],
                                              p.getQuaternionFromEuler([0, 0, cube_heading]))
            env.removed_cube_ids_set.discard(cube_id)
            env.available_cube_ids_set.add(cube_id)
        else:
            p.resetBasePositionAndOrientation(cube_id, [0, 0, -1000], [0, 0, 0, 1])
            env.removed_cube_ids_set.add(cube_id)
            env.available_cube_ids_set.discard(cube_id)
        p.resetBaseVelocity(cube_id, [0, 0, 0], [0, 0, 0])


def run_replay(args, out, yaml, p, environment, observer):
    """Plays each case of a `cases` file again in their own environment, from the recorded scene's
    poses alone (x, y and heading), as our side does: heights, tilts and velocities are dropped and
    the constraint is re-aimed at the pose. One world serves a layout's cases in order, so the
    contact points of the step before, a few micrometres off at most, keep their warm-started
    impulses. The difference from their own run is the floor of the trajectory test: how far a
    state that small apart can land."""
    cases = [json.loads(line) for line in open(args.cases) if line.strip()]
    overrides = {'use_shortest_path_movement': False} if args.straight else {}
    env, layout = None, None
    for case in cases:
        if case['layout'] != layout:
            if env is not None:
                env.close()
            layout = case['layout']
            env = make_env(environment, yaml, args.anchor, case['env'], args.seed + layout, **overrides)
            observer.env = env
            env.reset()
        place_scene(p, env, case['scene'])
        record = step_record(p, env, observer, case['action'])
        record.update({'env': case['env'], 'layout': layout, 'index': case['index']})
        fidelity_records.check_step_record(record)
        out.write(json.dumps(record) + '\n')
    if env is not None:
        env.close()


def authors_channel_names(env):
    """Their state's channels in their order (their get_state), by our channel names."""
    names = ['overhead_map', 'robot']
    if env.use_distance_to_receptacle_channel:
        names.append('distance_to_receptacle')
    if env.use_shortest_path_to_receptacle_channel:
        names.append('shortest_path_to_receptacle')
    if env.use_shortest_path_channel:
        names.append('shortest_path_from_robot')
    if env.use_position_channel:
        names += ['position_x', 'position_y']
    return names


def cube_tilt_deg(p, orientation):
    """Angle between a cube's own z axis and the world's z axis (0 for a cube resting upright)."""
    z_axis_z = p.getMatrixFromQuaternion(orientation)[8]
    return math.degrees(math.acos(max(-1.0, min(1.0, z_axis_z))))


class TaskRecorder:
    """Reads what one of their steps computes, by wrapping three of their methods on the instance:
    _update_state (the poses each view is taken from: the robot pose their camera uses, and every
    cube in play), _shortest_path_distance (each partial-reward distance, with the position it was
    measured from) and _remove_cube (a cube's pose just before it is removed)."""

    def __init__(self, p, env):
        self.p, self.env = p, env
        self.recording = False
        self.views, self.distances, self.removed_poses = [], [], {}
        update_state, path_distance, remove_cube = env._update_state, env._shortest_path_distance, env._remove_cube

        def _update_state():
            if self.recording:
                self.views.append(self.view())
            return update_state()

        def _shortest_path_distance(source_position, target_position, configuration_space=None):
            result = path_distance(source_position, target_position, configuration_space=configuration_space)
            if self.recording:
                self.distances.append((tuple(source_position[:2]), configuration_space is None, float(result)))
            return result

        def _remove_cube(cube_id, out_of_bounds=False):
            if self.recording:
                position, orientation = p.getBasePositionAndOrientation(cube_id)
                self.removed_poses[env.cube_ids.index(cube_id)] = [
                    position[0], position[1], position[2], heading_of(p, orientation)]
            return remove_cube(cube_id, out_of_bounds=out_of_bounds)

        env._update_state, env._shortest_path_distance, env._remove_cube = (
            _update_state, _shortest_path_distance, _remove_cube)

    def view(self):
        env, p = self.env, self.p
        cubes = []
        for index, cube_id in enumerate(env.cube_ids):
            if cube_id in env.removed_cube_ids_set:
                continue
            position, orientation = p.getBasePositionAndOrientation(cube_id)
            cubes.append([index, position[0], position[1], position[2], heading_of(p, orientation),
                          cube_tilt_deg(p, orientation)])
        robot = [env.robot_position[0], env.robot_position[1], math.remainder(env.robot_heading, 2 * math.pi)]
        return {'robot': robot, 'cubes': cubes}

    def begin(self):
        self.recording = True
        self.views, self.distances, self.removed_poses = [], [], {}

    def end(self):
        self.recording = False


def write_state(states_file, state):
    """Appends their state (rows x cols x channels) as float32 channels x rows x cols; returns its offset."""
    import numpy as np
    offset = states_file.tell()
    np.ascontiguousarray(np.transpose(state, (2, 0, 1)), dtype=np.float32).tofile(states_file)
    return offset


def fresh_map_state(env):
    """Clears their maps and takes one view from the current poses, as their reset does; returns the state."""
    env.global_overhead_map = env._create_padded_room_zeros()
    env.occupancy_map = env._create_padded_room_zeros()
    env.robot_position, env.robot_heading = env._get_robot_pose()
    env._update_state()
    return env.get_state()


def our_crop(global_map, robot_x_m, robot_y_m, heading_rad):
    """A global map sampled as our LocalCrop samples it: crop pixel (i, j) takes the map pixel under
    the robot-frame offset (x right = -0.5 + j/96, y forward = 0.5 - i/96); off the map 0."""
    import numpy as np
    size = 96
    i, j = np.meshgrid(np.arange(size), np.arange(size), indexing='ij')
    right, forward = -0.5 + j / size, 0.5 - i / size
    c, s = math.cos(heading_rad), math.sin(heading_rad)
    x = robot_x_m + right * s + forward * c
    y = robot_y_m - right * c + forward * s
    rows, cols = global_map.shape
    row = np.floor(rows / 2 - y * size).astype(np.int64)
    col = np.floor(cols / 2 + x * size).astype(np.int64)
    inside = (row >= 0) & (col >= 0) & (row < rows) & (col < cols)
    return np.where(inside, global_map[np.clip(row, 0, rows - 1), np.clip(col, 0, cols - 1)], 0).astype(np.float32)


def our_crop_states(environment, env, channels):
    """Two states made from their last view's maps, to tell apart where ours differs: their global maps
    sampled with our crop, and the same with the overhead map rebuilt so that the highest point of
    each pixel wins (their code writes the points sorted by falling height, so the lowest is written
    last). Only the paper configs' channels (overhead, robot, the two shortest-path distances)."""
    import numpy as np
    unsupported = [c for c in channels if c not in ('overhead_map', 'robot', 'shortest_path_to_receptacle',
                                                    'shortest_path_from_robot')]
    if unsupported:
        raise SystemExit(f'authors_env.py task: channels {unsupported} are not compared; use a paper config')
    x, y, heading = env.robot_position[0], env.robot_position[1], env.robot_heading
    points, seg = env._get_new_observation()
    flat = np.concatenate((points, seg[:, :, np.newaxis]), axis=2).reshape(-1, 4)
    flat = flat[np.argsort(flat[:, 2], kind='stable')]
    pixel_i, pixel_j = environment.position_to_pixel_indices(flat[:, 0], flat[:, 1], env.global_overhead_map.shape)
    highest = env._create_padded_room_zeros()
    highest[pixel_i, pixel_j] = flat[:, 3]
    global_maps = {'overhead_map': env.global_overhead_map}
    if 'shortest_path_to_receptacle' in channels:
        global_maps['shortest_path_to_receptacle'] = env._create_global_shortest_path_to_receptacle_map()
    if 'shortest_path_from_robot' in channels:
        global_maps['shortest_path_from_robot'] = env._create_global_shortest_path_map(env.robot_position)
    cropped = []
    for channel in channels:
        if channel == 'robot':
            cropped.append(env.robot_state_channel)
            continue
        local = our_crop(global_maps[channel], x, y, heading)
        if channel != 'overhead_map':
            local -= local.min()
        cropped.append(local)
    with_highest = list(cropped)
    with_highest[channels.index('overhead_map')] = our_crop(highest, x, y, heading)
    return np.stack(cropped, axis=2), np.stack(with_highest, axis=2)


def run_task(args, out, yaml, p, environment, observer):
    import numpy as np
    rng = np.random.RandomState(args.seed)
    with open(args.states, 'wb') as states_file:
        for layout in range(args.layouts):
            env = make_env(environment, yaml, args.anchor, args.env, args.seed + layout)
            observer.env = env
            env.reset()
            recorder = TaskRecorder(p, env)
            channels = authors_channel_names(env)
            for index in range(args.actions):
                state_before = write_state(states_file, fresh_map_state(env))
                their_maps_our_crop, highest_our_crop = our_crop_states(environment, env, channels)
                variants = {'their_maps_our_crop_offset': write_state(states_file, their_maps_our_crop),
                            'highest_point_our_crop_offset': write_state(states_file, highest_our_crop)}
                start = scene(p, env)
                # The robot pose their state and plan were computed from (their heading formula).
                start['robot'] = recorder.view()['robot']
                positions_before = {c[0]: (c[1], c[2]) for c in start['cubes']}
                # Their distance with source and target swapped (the field from the receptacle, the path
                # traced back from the cube, as ours measures it), to tell the direction from the rest.
                reversed_distances = {str(c[0]): float(env._shortest_path_distance(env.receptacle_position, c[1:4]))
                                      for c in start['cubes']}
                action = int(rng.randint(env.get_action_space()))
                recorder.begin()
                record = step_record(p, env, observer, action)
                recorder.end()
                views = recorder.views
                final_cubes = {c[0]: c[1:5] for c in views[-1]['cubes']}
                final_cubes.update(recorder.removed_poses)
                distances_before, distances_after = {}, {}
                for position, before, distance_m in recorder.distances:
                    if before:
                        matches = [i for i, xy in positions_before.items() if xy == position]
                        target = distances_before
                    else:
                        matches = [i for i, c in final_cubes.items() if (c[0], c[1]) == position]
                        target = distances_after
                    if len(matches) == 1:
                        target[str(matches[0])] = distance_m
                record.update({
                    'env': args.env, 'layout': layout, 'index': index, 'scene': start, 'channels': channels,
                    'state_before_offset': state_before, 'state_before_variants': variants,
                    'state_after_offset': write_state(states_file, env.get_state()),
                    # Their info's ministeps (their distance of the completed segments / ministep_size).
                    'ministeps': record['distance_m'] / env.ministep_size,
                    # Their turn (heading_difference of their step), from the final view's heading.
                    'turn_rad': math.remainder(views[-1]['robot'][2] - start['robot'][2], 2 * math.pi),
                    'views': views,
                    'cubes_final': [[i] + final_cubes[i] for i in sorted(final_cubes)],
                    'cube_distances_before_m': distances_before, 'cube_distances_after_m': distances_after,
                    'cube_distances_receptacle_to_cube_m': reversed_distances,
                    'cubes_after': cube_poses(p, env)})
                fidelity_records.check_step_record(record)
                out.write(json.dumps(record) + '\n')
                if record['done']:
                    break
            env.close()


# Our state's channels in our order (docs/SIMULATION.md, "State channels, in order").
OUR_CHANNELS = ['overhead_map', 'robot', 'shortest_path_from_robot', 'shortest_path_to_receptacle']


def run_policy(args, out, yaml, p, environment, observer):
    """A trained TorchScript policy of ours acting greedily in their environment, observing their state
    (their channels put in our order); one record per episode."""
    import numpy as np
    import torch
    torch.set_num_threads(1)
    model = torch.jit.load(args.model, map_location='cpu').eval()
    for episode in range(args.episodes):
        env = make_env(environment, yaml, args.anchor, args.env, args.seed + episode)
        observer.env = env
        state = env.reset()
        channels = authors_channel_names(env)
        if sorted(channels) != sorted(OUR_CHANNELS):
            raise SystemExit(f'authors_env.py policy: their {args.env} config gives channels {channels}; '
                             f'the policy reads {OUR_CHANNELS}')
        order = [channels.index(name) for name in OUR_CHANNELS]
        steps = collisions = nonmovements = 0
        wall0 = time.perf_counter()
        while True:
            x = torch.from_numpy(np.ascontiguousarray(np.transpose(state, (2, 0, 1))[order], dtype=np.float32))
            with torch.no_grad():
                action = int(model(x[None]).reshape(-1).argmax())
            before = robot_pose(p, env)
            observer.steps, observer.hit = 0, False
            distance0 = env.robot_cumulative_distance
            state, _, done, info = env.step(action)
            after = robot_pose(p, env)
            moved = info['cumulative_distance'] - distance0
            turned = abs(math.remainder(after[2] - before[2], 2 * math.pi))
            steps += 1
            collisions += bool(observer.hit)
            nonmovements += bool(moved < 0.005 and turned < math.radians(1))
            if done:
                break
        out.write(json.dumps({'env': args.env, 'episode': episode, 'seed': args.seed + episode,
                              'cubes': int(info['cumulative_cubes']), 'steps': steps,
                              'distance_m': float(info['cumulative_distance']), 'collisions': collisions,
                              'nonmovements': nonmovements, 'wall_s': time.perf_counter() - wall0}) + '\n')


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--anchor', required=True, help="folder where ../shared/anchor/build.sh built their environment")
    sub = parser.add_subparsers(dest='mode', required=True)
    random_parser = sub.add_parser('random')
    random_parser.add_argument('--env', required=True, choices=sorted(ENVS))
    random_parser.add_argument('--n', type=int, default=3000)
    random_parser.add_argument('--seed', type=int, default=0)
    random_parser.add_argument('--straight', action='store_true', help='straight-line movement (no shortest paths)')
    random_parser.add_argument('--episode-actions', type=int, default=0,
                               help='reset after this many actions (0: when the episode ends); many short '
                                    'episodes measure what follows a start, such as a robot wedged in a column')
    cases_parser = sub.add_parser('cases')
    cases_parser.add_argument('--env', required=True, choices=sorted(ENVS))
    cases_parser.add_argument('--layouts', type=int, default=20)
    cases_parser.add_argument('--actions', type=int, default=30)
    cases_parser.add_argument('--seed', type=int, default=0)
    cases_parser.add_argument('--straight', action='store_true', help='straight-line movement (no shortest paths)')
    for mode_parser in (random_parser, cases_parser):
        mode_parser.add_argument('--paced', action='store_true',
                                 help='play actions only as stdin grants them (interleave.py: a count a line; '
                                      'an empty line out says waiting)')
    replay_parser = sub.add_parser('replay')
    replay_parser.add_argument('--cases', required=True, help="a file the `cases` mode wrote")
    replay_parser.add_argument('--seed', type=int, default=0, help='the --seed the cases were made with')
    replay_parser.add_argument('--straight', action='store_true', help='straight-line movement (no shortest paths)')
    task_parser = sub.add_parser('task')
    task_parser.add_argument('--env', required=True, choices=sorted(ENVS))
    task_parser.add_argument('--layouts', type=int, default=10)
    task_parser.add_argument('--actions', type=int, default=30)
    task_parser.add_argument('--seed', type=int, default=0)
    task_parser.add_argument('--states', required=True, help='file the states are written to (float32)')
    policy_parser = sub.add_parser('policy')
    policy_parser.add_argument('--env', required=True, choices=sorted(ENVS))
    policy_parser.add_argument('--model', required=True, help='a TorchScript policy of ours (sam_learner policy.pt)')
    policy_parser.add_argument('--episodes', type=int, default=20)
    policy_parser.add_argument('--seed', type=int, default=0, help='episode k is their environment seeded with seed + k')
    args = parser.parse_args()
    if args.mode == 'policy' and not Path(args.model).is_file():
        parser.error(f'--model {args.model}: no such file')
    if args.mode == 'replay' and not Path(args.cases).is_file():
        parser.error(f'--cases {args.cases}: no such file (write one with the cases mode)')
    if args.mode == 'random' and args.episode_actions < 0:
        parser.error(f'--episode-actions {args.episode_actions}: must be 0 (play each episode out) or more')
    if not (Path(args.anchor) / 'env' / 'environment.py').exists():
        parser.error(f'--anchor {args.anchor}: no env/environment.py there; build it with ../shared/anchor/build.sh')
    out, yaml, p, environment = load_authors(args.anchor)
    modes = {'random': run_random, 'cases': run_cases, 'replay': run_replay, 'task': run_task, 'policy': run_policy}
    modes[args.mode](args, out, yaml, p, environment, Observer(p))


if __name__ == '__main__':
    main()
