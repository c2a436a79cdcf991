#!/usr/bin/python3
"""scripts/fidelity/compare_builds.py with the same probe as both builds, on cases made here
(SmallEmpty's walls, a robot and three cubes, random actions): the two sides do the same work, the
ratio is printed for every chunk pair, free-running is other work than loading every case, and a probe that is not there is refused by name.
  compare_builds_test.py PROBE"""
import json
import random
import re
import subprocess
import sys
import tempfile
from pathlib import Path

SCRIPT = Path(__file__).resolve().parents[3] / 'scripts' / 'fidelity' / 'compare_builds.py'


def scene(rng):
    walls = [{'x_m': -1.2, 'y_m': 0.0, 'heading_rad': 0.0, 'kind': 'box', 'length_m': 1.4, 'width_m': 0.5},
             {'x_m': 1.2, 'y_m': 0.0, 'heading_rad': 0.0, 'kind': 'box', 'length_m': 1.4, 'width_m': 0.5},
             {'x_m': 0.0, 'y_m': -0.95, 'heading_rad': 0.0, 'kind': 'box', 'length_m': 3.8, 'width_m': 1.4},
             {'x_m': 0.0, 'y_m': 0.95, 'heading_rad': 0.0, 'kind': 'box', 'length_m': 3.8, 'width_m': 1.4}]
    cubes = [{'x_m': rng.uniform(-0.3, 0.3), 'y_m': rng.uniform(-0.15, 0.15), 'heading_rad': rng.uniform(-3, 3)}
             for _ in range(3)]
    return {'room_length_m': 1.0, 'room_width_m': 0.5, 'obstacles': walls,
            'robot': {'x_m': -0.3, 'y_m': 0.0, 'heading_rad': rng.uniform(-3, 3)}, 'cubes': cubes}


def main():
    probe = sys.argv[1]
    rng = random.Random(5)
    with tempfile.TemporaryDirectory() as folder:
        cases = Path(folder) / 'cases.jsonl'
        cases.write_text(''.join(json.dumps({'env': 'SmallEmpty', 'layout': 0, 'index': i,
                                             'action': rng.randrange(96 * 96), 'scene': scene(rng)}) + '\n'
                                 for i in range(6)))
        out = subprocess.run(['/usr/bin/python3', str(SCRIPT), '--before', probe, '--after', probe,
                              '--cases', str(cases), '--straight', '--chunk', '3', '--repeats', '1'],
                             check=True, capture_output=True, text=True).stdout
        print(out)
        assert '6 cases in 2 chunks of up to 3' in out, out
        steps = re.findall(r'(\d+) physics steps in 6 cases', out)
        assert len(steps) == 2 and steps[0] == steps[1] and int(steps[0]) > 0, steps
        assert re.search(r'median \d+\.\d{3} \(quartiles \d+\.\d{3}-\d+\.\d{3}, 2 chunk pairs\)', out), out
        assert 'warning' not in out, out
        # Free-running, the cases after a chunk's first play on from our own end poses: other work.
        free = subprocess.run(['/usr/bin/python3', str(SCRIPT), '--before', probe, '--after', probe,
                               '--cases', str(cases), '--straight', '--free-run', '--chunk', '3', '--repeats', '1'],
                              check=True, capture_output=True, text=True).stdout
        free_steps = re.findall(r'(\d+) physics steps in 6 cases', free)
        assert len(free_steps) == 2 and free_steps[0] == free_steps[1] and free_steps[0] != steps[0], (free_steps, steps)

        missing = subprocess.run(['/usr/bin/python3', str(SCRIPT), '--before', str(Path(folder) / 'no_probe'),
                                  '--after', probe, '--cases', str(cases)], capture_output=True, text=True)
        assert missing.returncode == 2 and 'no_probe is not an executable file' in missing.stderr, missing.stderr
    print('compare builds test passed')


if __name__ == '__main__':
    main()
