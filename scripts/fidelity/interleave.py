"""Two simulations timed in turns, a few actions each, so that both meet the same spells of the
machine (this VM slows down by 30-50% for a minute or two at a time, and a comparison of two runs
made one after the other is at the mercy of which one a spell met).

The protocol, spoken by sam_fidelity_probe --paced and authors_env.py --paced (PacedSide below)
and driven by PacedRun: the run writes its JSON records to stdout, one a line, and an empty line
each time it stops to wait (after its set-up, and when the actions it was granted are played);
each line the driver writes to its stdin grants it that many more actions; the end of stdin ends
the run. Everything a run does between two waits (a reset, a new layout) belongs to its turn, so
while one side plays, the other is blocked on a read and takes no CPU.
"""
import json
import subprocess
import sys
import tempfile


class PacedSide:
    """The run's side: `grant()` before each action; False once stdin has ended."""

    def __init__(self, paced, out, stdin=None):
        self.paced = paced
        self.out = out
        self.stdin = stdin if stdin is not None else sys.stdin
        self.granted = 0

    def grant(self):
        if not self.paced:
            return True
        if self.granted == 0:
            self.out.write('\n')
            self.out.flush()
            line = self.stdin.readline()
            if not line:
                return False
            text = line.strip()
            if not text.isdigit() or int(text) < 1:
                raise ValueError(f'--paced: stdin line {text!r} is not a grant; each line is a count of actions, '
                                 f'1 or more')
            self.granted = int(text)
        self.granted -= 1
        return True


class PacedRun:
    """The driver's side for one run: starts `command` (which must speak the protocol) and waits
    for its set-up; `play(count)` grants count actions and collects their records."""

    def __init__(self, name, command, env=None):
        self.name = name
        self.command = [str(c) for c in command]
        self.records = []
        self.finished = False
        self.stderr = tempfile.TemporaryFile(mode='w+')  # a pipe could fill up and block the run
        self.process = subprocess.Popen(self.command, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                        stderr=self.stderr, text=True, env=env)
        self._until_waiting()

    def play(self, count):
        """Grants count actions; returns the records they wrote (fewer where the run ended)."""
        if self.finished:
            return []
        self.process.stdin.write(f'{count}\n')
        self.process.stdin.flush()
        return self._until_waiting()

    def close(self):
        """Ends the run (at its next wait, if it has not finished) and checks how it exited."""
        if not self.finished:
            self.process.stdin.close()
            self._until_waiting()
        if not self.process.stdin.closed:
            self.process.stdin.close()

    def _until_waiting(self):
        start = len(self.records)
        for line in self.process.stdout:
            if line == '\n':
                return self.records[start:]
            self.records.append(json.loads(line))
        self.finished = True
        code = self.process.wait()
        self.stderr.seek(0)
        if code != 0:
            raise RuntimeError(f'{self.name}: {" ".join(self.command)} exited with {code}:\n'
                               f'{self.stderr.read()[-2000:]}')
        return self.records[start:]


def interleave(runs, chunk):
    """Grants `chunk` actions to each run in turn, in the order given, until all have finished.
    Returns the schedule: (name, records played) per turn."""
    if chunk < 1:
        raise ValueError(f'interleave: chunk {chunk}: at least 1 action a turn')
    schedule = []
    try:
        while not all(run.finished for run in runs):
            for run in runs:
                if not run.finished:
                    schedule.append((run.name, len(run.play(chunk))))
    finally:
        for run in runs:
            if not run.finished:  # an error in another run: this one is not waited for
                run.process.kill()
                run.process.wait()
            run.process.stdin.close()
            run.stderr.close()
    return schedule
