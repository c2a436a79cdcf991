#!/usr/bin/python3
"""What a user sees from sam_learner and sam_eval on the command line: results on stdout (a JSON
parser reads them), logs on stderr with a one-line summary, errors in our words with exit 2 (bad
flags, configs, environments and model files),
no run folder left behind when the servers cannot be reached, and Ctrl-C checkpointing.

  command_line_test.py --learner build/learner/sam_learner --eval build/learner/sam_eval
"""
import argparse
import json
import os
import pathlib
import shutil
import signal
import subprocess
import sys
import tempfile
import time


def run(command, **kwargs):
    return subprocess.run(command, capture_output=True, text=True, timeout=300, **kwargs)


def check(condition, what, result=None):
    if not condition:
        detail = '' if result is None else '\nexit {}\nstdout:\n{}\nstderr:\n{}'.format(
            result.returncode, result.stdout[-3000:], result.stderr[-3000:])
        sys.exit('FAILED: ' + what + detail)
    print('ok: ' + what)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument('--learner', required=True)
    parser.add_argument('--eval', required=True)
    args = parser.parse_args()
    work = pathlib.Path(tempfile.mkdtemp(prefix='sam_cli_test_'))

    # sam_eval > eval.json: stdout is exactly one JSON document; the logs and the summary are on stderr.
    result = run([args.eval, '--random', '--env', 'SmallEmpty', '--episodes', '2', '--set', 'inactivity_cutoff=10',
                  '--out', str(work / 'eval')])
    check(result.returncode == 0, 'sam_eval --random runs', result)
    summary = json.loads(result.stdout)
    check(summary['episodes'] == 2 and len(summary['cubes_per_episode']) == 2, 'its stdout parses as JSON with both episodes', result)
    check('sam_eval: 2 episodes' in result.stderr and 'cubes per episode' in result.stderr,
          'stderr ends with a one-line human summary', result)
    check('[info]' not in result.stdout, 'no log line on stdout', result)

    # A model that is not there: our words, exit 2, no LibTorch stack.
    result = run([args.eval, '--model', str(work / 'missing.pt'), '--env', 'SmallEmpty'])
    check(result.returncode == 2 and 'does not exist' in result.stderr and 'Exception raised from' not in result.stderr,
          'a missing model is a short error with exit 2', result)
    (work / 'not_a_model.pt').write_text('hello')
    result = run([args.eval, '--model', str(work / 'not_a_model.pt'), '--env', 'SmallEmpty'])
    check(result.returncode == 2 and 'is not a TorchScript policy' in result.stderr,
          'a file that is not a model says so', result)

    # A misspelt config key: did you mean.
    result = run([args.learner, '--env', 'SmallEmpty', '--set', 'num_cube=3', '--dry-run'])
    check(result.returncode == 2 and "did you mean 'num_cubes'" in result.stderr, 'a misspelt key gets "did you mean"',
          result)
    result = run([args.learner, '--env', 'SmallEmty', '--dry-run'])
    check(result.returncode == 2 and "did you mean 'SmallEmpty'" in result.stderr, 'so does a misspelt preset', result)
    result = run([args.eval, '--random', '--env', 'NoSuchRoom', '--out', str(work / 'bad_env')])
    check(result.returncode == 2 and 'NoSuchRoom' in result.stderr, 'sam_eval exits 2 for an unknown environment', result)

    # --list-keys: every key, learner's and environment's, with the value the flags give it and its meaning.
    result = run([args.learner, '--env', 'LargeColumns', '--set', 'batch_size=16', '--list-keys'])
    check(result.returncode == 0, 'sam_learner --list-keys runs', result)
    rows = {line.split()[0]: line for line in result.stdout.splitlines()[1:]}
    dry = json.loads(run([args.learner, '--env', 'LargeColumns', '--dry-run']).stdout)
    check(set(rows) == set(dry), 'it lists exactly the keys --dry-run prints', result)
    check(rows['batch_size'].split()[2] == '16' and rows['obstacle_config'].split()[2] == 'large_columns',
          'with the values --env and --set give them', result)
    check(all(len(line.split()) >= 4 for line in rows.values()), 'and a meaning for every key', result)

    # A flag CLI11 does not know, or a value its check refuses: exit 2 (not CLI11's own 105-109).
    for command in ([args.learner, '--no-such-flag'], [args.eval, '--random', '--episodes', '0'],
                    [args.learner, '--servers', 'no-port-here', '--env', 'SmallEmpty', '--out', str(work / 'bad')]):
        result = run(command)
        check(result.returncode == 2, ' '.join(command[1:]) + ' exits 2', result)

    # Servers that cannot be reached leave no empty run folder behind.
    result = run([args.learner, '--env', 'SmallEmpty', '--servers', '127.0.0.1:1', '--out', str(work / 'nothing')])
    check(result.returncode == 1 and not (work / 'nothing').exists(),
          'exit 1 (a runtime failure) and no run folder when no server answers', result)

    # Ctrl-C: checkpoint, say how to resume, exit 130; --resume then continues.
    run_dir = work / 'interrupted'
    learner = subprocess.Popen([args.learner, '--env', 'SmallEmpty', '--set', 'network=small', '--set', 'learning_starts=20',
                                '--set', 'total_timesteps=100000', '--set', 'batch_size=4', '--set', 'checkpoint_freq=100000',
                                '--out', str(run_dir)],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 120
    while time.time() < deadline and not (run_dir / 'steps.csv').exists():
        time.sleep(0.2)
    time.sleep(3)
    learner.send_signal(signal.SIGINT)
    stdout, stderr = learner.communicate(timeout=120)
    result = subprocess.CompletedProcess(learner.args, learner.returncode, stdout, stderr)
    check(learner.returncode == 130, 'Ctrl-C exits 130', result)
    check('interrupted at transition' in stderr and '--resume ' + str(run_dir) in stderr,
          'it says where it stopped and how to resume', result)
    check(json.loads(stdout)['interrupted'] is True, 'stdout says interrupted', result)
    check(any((run_dir / 'checkpoints').iterdir()), 'a checkpoint was written', result)
    lines = stderr.splitlines()
    check(any(line.startswith('random warm-up [') and 'ETA ?' in line for line in lines),
          'progress names the warm-up phase and promises no ETA from it', result)
    check(not any(' loss nan ' in line for line in lines) and any(' loss - ' in line for line in lines),
          'before the first loss is logged it shows "loss -", not nan', result)
    check(any(line.startswith('training [') and 'ETA ?' not in line for line in lines),
          'then the training phase, with an ETA from the recent rate', result)
    check('budget: 20 random warm-up transitions' in stderr and '= 100020 transitions in all' in stderr,
          'the log states the whole budget', result)

    # A finished run continued to a larger budget (what run.sh does when SAM_TRANSITIONS grows).
    small = work / 'small'
    base = [args.learner, '--env', 'SmallEmpty', '--set', 'network=small', '--set', 'learning_starts=20',
            '--set', 'batch_size=4', '--no-progress']
    result = run(base + ['--set', 'total_timesteps=10', '--out', str(small)])
    check(result.returncode == 0 and json.loads(result.stdout)['transitions'] == 30, 'a 20 + 10 run finishes', result)
    result = run([args.learner, '--resume', str(small), '--set', 'total_timesteps=25', '--no-progress'])
    out = json.loads(result.stdout) if result.returncode == 0 else {}
    check(out.get('transitions') == 45 and out.get('total_transitions') == 45,
          '--resume with a larger total_timesteps continues it to the new budget', result)
    shutil.rmtree(work)
    print('command line: all checks passed')


if __name__ == '__main__':
    main()
