#!/usr/bin/python3
"""scripts/fidelity/interleave.py with two real runs of our probe (sam_fidelity_probe --paced):
they play in turns of the given size, the run that waits takes no CPU while the other plays, pacing
changes no record, a run that ends early is seen, and compare.py writes each side's records and
stops on two runs that differ. The run's side of the protocol in Python (PacedSide, which the
authors' environment speaks) is tested on text streams, with the probe's error for a bad grant.
  interleave_test.py PROBE"""
import io
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[3] / 'scripts' / 'fidelity'))
import compare  # noqa: E402
import interleave  # noqa: E402


def cpu_ticks(pid):
    """utime + stime of a process, in clock ticks (/proc/PID/stat fields 14 and 15)."""
    fields = Path(f'/proc/{pid}/stat').read_text().rsplit(')', 1)[1].split()
    return int(fields[11]) + int(fields[12])


def unpaced(probe, *flags):
    out = subprocess.run([probe, *flags], check=True, capture_output=True, text=True).stdout
    return [json.loads(line) for line in out.splitlines() if line.strip()]


def main():
    probe = sys.argv[1]
    env = dict(os.environ, LP_NUM_THREADS='1')
    random_a = ['random', '--env', 'SmallEmpty', '--n', '7', '--seed', '3']
    random_b = ['random', '--env', 'SmallColumns', '--n', '5', '--seed', '4']

    # Turns of 3 actions, A then B, until both have played all of theirs; B ends first.
    a = interleave.PacedRun('a', [probe, *random_a, '--paced'], env=env)
    b = interleave.PacedRun('b', [probe, *random_b, '--paced'], env=env)
    schedule = interleave.interleave([a, b], 3)
    assert schedule == [('a', 3), ('b', 3), ('a', 3), ('b', 2), ('a', 1)], schedule
    assert a.finished and b.finished
    # Pacing changes no record: the same as a run without it, but for the times.
    for run, flags in ((a, random_a), (b, random_b)):
        assert [compare.without_times(r) for r in run.records] == \
            [compare.without_times(r) for r in unpaced(probe, *flags)], run.name

    # While one run plays its turn, the other waits blocked on its read and takes no CPU.
    a = interleave.PacedRun('a', [probe, 'random', '--env', 'LargeColumns', '--n', '40', '--seed', '1', '--paced'],
                            env=env)
    b = interleave.PacedRun('b', [probe, 'random', '--env', 'LargeColumns', '--n', '40', '--seed', '2', '--paced'],
                            env=env)
    for _ in range(2):
        waiting = cpu_ticks(b.process.pid)
        busy = cpu_ticks(a.process.pid)
        assert len(a.play(20)) == 20
        assert cpu_ticks(a.process.pid) > busy, 'the playing run took no CPU'
        assert cpu_ticks(b.process.pid) == waiting, 'the waiting run took CPU during the other\'s turn'
        a, b = b, a
    # Closing a run before its end ends it at its wait, cleanly.
    for run in (a, b):
        run.close()
        assert run.finished and run.process.returncode == 0 and len(run.records) == 20, (run.name, len(run.records))

    # Cases are paced too: three cases in turns of 2 with another run.
    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        room = {'room_length_m': 1.0, 'room_width_m': 0.5, 'obstacles': [],
                'robot': {'x_m': -0.3, 'y_m': 0.0, 'heading_rad': 0.0},
                'cubes': [{'x_m': 0.3, 'y_m': 0.1, 'heading_rad': 0.0}]}
        cases = folder / 'cases.jsonl'
        cases.write_text(''.join(json.dumps({'env': 'SmallEmpty', 'layout': 0, 'index': i, 'action': action,
                                             'scene': room}) + '\n' for i, action in enumerate([2352, 100, 4000])))
        case_flags = ['cases', '--cases', str(cases), '--straight', '--free-run']
        sides = [('ours', [probe, *case_flags], folder / 'ours.jsonl'),
                 ('other', [probe, *random_b], folder / 'other.jsonl')]
        schedule = compare.run_in_turns(sides, 2, None)
        assert schedule == [('ours', 2), ('other', 2), ('ours', 1), ('other', 2), ('other', 1)], schedule
        assert [r['index'] for r in compare.read_records(folder / 'ours.jsonl')] == [0, 1, 2]
        assert [compare.without_times(r) for r in compare.read_records(folder / 'other.jsonl')] == \
            [compare.without_times(r) for r in unpaced(probe, *random_b)]
        assert not list(folder.glob('*.partial'))
        # The determinism check passes on the same records and stops the harness on others.
        compare.require_same_records(folder / 'other.jsonl', folder / 'other.jsonl', 'our')
        try:
            compare.require_same_records(folder / 'ours.jsonl', folder / 'other.jsonl', 'our')
            raise AssertionError('two different runs were taken for the same')
        except SystemExit as stop:
            assert 'not deterministic' in str(stop), stop

    # A bad grant: the probe says what a grant is and exits with 2; the driver reports it by name.
    bad = subprocess.run([probe, *random_a, '--paced'], input='two\n', capture_output=True, text=True)
    assert bad.returncode == 2, bad.returncode
    assert "--paced: stdin line 'two' is not a grant; each line is a count of actions, 1 or more" in bad.stderr
    run = interleave.PacedRun('a', [probe, *random_a, '--paced'], env=env)
    run.process.stdin.write('0\n')
    run.process.stdin.flush()
    try:
        run._until_waiting()
        raise AssertionError('a refused grant went unnoticed')
    except RuntimeError as error:
        assert str(error).startswith('a: ') and 'exited with 2' in str(error) and "line '0'" in str(error), error
    try:
        interleave.interleave([], 0)
        raise AssertionError('a turn of 0 actions was accepted')
    except ValueError as error:
        assert 'at least 1' in str(error)

    # The run's side in Python: waits (an empty line) before the first action and after each grant.
    out, stdin = io.StringIO(), io.StringIO('2\n1\n')
    side = interleave.PacedSide(True, out, stdin)
    assert [side.grant() for _ in range(4)] == [True, True, True, False]
    assert out.getvalue() == '\n\n\n', repr(out.getvalue())
    assert all(interleave.PacedSide(False, io.StringIO(), io.StringIO('')).grant() for _ in range(3))
    for text in ('0\n', '-3\n', 'x\n'):
        try:
            interleave.PacedSide(True, io.StringIO(), io.StringIO(text)).grant()
            raise AssertionError(f'grant {text!r} was accepted')
        except ValueError as error:
            assert 'is not a grant' in str(error), error
    print('interleave test passed')


if __name__ == '__main__':
    main()
