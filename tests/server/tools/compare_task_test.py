#!/usr/bin/python3
"""scripts/fidelity/compare_task.py on our probe's task mode and made-up records of the authors'
side (their environment is not built here): a step that moved nothing, at its own poses, scores
only the non-movement penalty and gives every cube the distance it had; states that differ in a
known number of pixels give that share (a class exactly; a distance beyond 0.01 only); the reward's
difference is named with its case.
  compare_task_test.py SAM_FIDELITY_PROBE"""
import json
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[3] / 'scripts' / 'fidelity'))
import compare_task  # noqa: E402

import numpy as np  # noqa: E402

PIXELS = 96 * 96
CHANNELS = ['overhead_map', 'robot', 'shortest_path_to_receptacle', 'shortest_path_from_robot']  # their order
CUBES = [[3, 0.2, 0.1, 0.022, 0.1], [7, -0.3, -0.1, 0.022, 0.5]]  # [their index, x, y, z, yaw]
ROBOT = [0.0, 0.0, 0.3]


def authors_record(reward):
    scene = {'room_length_m': 1.0, 'room_width_m': 0.5, 'obstacles': [], 'robot': ROBOT, 'cubes': CUBES}
    return {'env': 'SmallEmpty', 'layout': 0, 'index': 0, 'action': 48 * 96 + 48, 'scene': scene,
            'views': [{'robot': ROBOT, 'cubes': [c + [0.0] for c in CUBES]}], 'cubes_final': CUBES,
            'collision': False, 'distance_m': 0.0, 'turn_rad': 0.0, 'cubes_after': CUBES, 'reward': reward,
            'ministeps': 0.0, 'cubes': 0, 'nonmovement': True, 'channels': CHANNELS,
            'cube_distances_before_m': {}, 'cube_distances_after_m': {}}


def main():
    probe = sys.argv[1]
    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        theirs = authors_record(reward=0.0)
        (folder / 'input.jsonl').write_text(json.dumps(compare_task.our_task_input(theirs)) + '\n')
        states_path = folder / 'states.f32'
        run = subprocess.run([probe, 'task', '--cases', str(folder / 'input.jsonl'), '--states', str(states_path)],
                             capture_output=True, text=True, check=True)
        ours = json.loads(run.stdout)
        at_poses = ours['at_authors_poses']
        assert at_poses['reward'] == -0.25 and at_poses['nonmovement'] and at_poses['cubes'] == 0, at_poses
        assert at_poses['cube_distances_after_m'] == ours['cube_distances_before_m'], ours
        assert sorted(ours['cube_distances_before_m']) == ['3', '7'], ours
        our_states = states_path.read_bytes()
        assert len(our_states) == 3 * len(ours['channels']) * PIXELS * 4, len(our_states)

        # Their states: ours in their channel order, with known differences.
        before = compare_task.read_state(our_states, ours['state_before_offset'], ours['channels'])
        changed = {name: channel.copy() for name, channel in before.items()}
        changed['overhead_map'].reshape(-1)[:92] += 0.125  # 92 pixels a class apart: 1% of the crop
        changed['shortest_path_to_receptacle'] += 0.005  # everywhere, within the tolerance
        changed['shortest_path_from_robot'].reshape(-1)[:46] += 0.02  # 46 pixels beyond it: 0.5%
        their_states = b''.join(np.ascontiguousarray(np.stack([c[name] for name in CHANNELS]), np.float32).tobytes()
                                for c in (changed, before, before))
        theirs.update({'state_before_offset': 0, 'state_after_offset': 4 * len(CHANNELS) * PIXELS,
                       'state_before_variants': {'their_maps_our_crop_offset': 4 * len(CHANNELS) * PIXELS,
                                                 'highest_point_our_crop_offset': 8 * len(CHANNELS) * PIXELS},
                       'reward': ours['reward'] + 0.1, 'ministeps': ours['ministeps'], 'cubes': ours['cubes'],
                       'cube_distances_before_m': ours['cube_distances_before_m']})
        result = compare_task.compare_room([theirs], their_states, [ours], our_states)

    shares = {key: values[0][0] for key, values in result['shares'].items()}
    assert abs(shares[('scene', 'overhead_map')] - 92 / PIXELS) < 1e-12, shares
    assert shares[('scene', 'robot')] == 0.0, shares
    assert shares[('scene', 'shortest_path_to_receptacle')] == 0.0, shares
    assert abs(shares[('scene', 'shortest_path_from_robot')] - 46 / PIXELS) < 1e-12, shares
    assert shares[('maps_only', 'overhead_map')] == 0.0, shares  # their second state is ours unchanged
    mean, p99, worst = result['rewards']['reward_own'].summary()
    assert mean == '0.1000' and p99 == '0.1000', (mean, p99)
    assert worst.startswith('SmallEmpty layout 0 step 0 action 4656'), worst
    assert result['rewards']['distance_before'].summary()[2] == 'none differ'
    assert result['same_cubes'] == {'own': 1, 'at_poses': 1} and result['same_nonmovement'] == 1, result
    print('compare_task_test: ok')


if __name__ == '__main__':
    main()
