#!/usr/bin/python3
"""Our double-DQN training step beside the authors' train(), from the same weights on the same batches.

  /usr/bin/python3 scripts/fidelity/compare_trainer.py --authors-git /path/to/spatial-action-maps/.git \\
      [--network small paper] [--steps 10] [--init-seed 0] [--batch-seed 0] [--batch-size 32] \\
      [--grad-norm-clipping X] [--probe build/learner/sam_train_step_probe] [--threads N] \\
      [--write-fixture tests/learner/fixtures/authors_train_steps_small.json]
  ... --authors-dir DIR   (a folder holding their train.py, models.py, resnet.py and policies.py)

For each network, build/learner/sam_train_step_probe builds our DqnAgent for the init seed, draws
--steps seeded minibatches (learner/tools/seeded_train_batches.h), runs one TrainStep per batch and
writes the batches, the initial parameters and every parameter after each step. This tool then
loads the same initial weights, by state-dict name, into the authors' network (their
policies.DenseActionSpacePolicy.build_network: DataParallel around models.DenseActionSpaceDQN),
copies them into their target network as their main() does, makes their optimizer as their main()
does (SGD(lr, momentum=0.9, weight_decay)), and calls their train(cfg, policy_net, target_net,
optimizer, batch, transform_func) on each batch, with their transform (ToTensor on the HWC float32
state, no scaling for float input; terminal transitions as next_state None). After each step it
compares the loss and every parameter with ours:

  relative difference of the loss  = |ours - theirs| / max(|theirs|, 1e-30)
  relative difference of a tensor  = max_i |ours_i - theirs_i| / max(max_i |theirs_i|, 1e-30)

and the table shows, per step, the largest over all tensors and the tensor it comes from. Exit 0
when every figure is within --tolerance (default 1e-5), 1 otherwise (2 for bad arguments).

The `small` network: their ResNet and head at our small widths, which their code cannot build as
shipped (ResNet.__init__ fixes 64/128/256/512 and DenseActionSpaceDQN 128/32). Their network is built
as shipped, then its stem (conv1), its four stages (made by their own ResNet._make_layer with their
BasicBlock) and the head's three 1x1 convolutions are replaced by modules of the widths our
parameters have (read from the probe's manifest, so that they come from learner/config/network_shape.cpp
alone). Their forward code (DenseActionSpaceDQN.forward, ResNet.features, BasicBlock.forward) runs
unchanged. The `paper` network is theirs unchanged, and its parameter shapes must equal ours.
Their ResNet also holds `resnet18.fc` (Linear(512, 1000)), which the dense network never uses: it gets
no gradient, so their SGD leaves it alone (checked), and ours does not have it.

--write-fixture PATH (one network only) writes their figures, for these seeds: the loss, the
gradient norm (the value their clip_grad_norm_ call returns, observed by wrapping it) and each
tensor's sum and sum of absolute values after each step, with the initial sums; the test
AuthorsTrainSteps (tests/learner/q_networks/authors_train_steps_test.cpp) checks ours against it
without their code. Python: Debian's /usr/bin/python3 with python3-torch and python3-torchvision.
"""
import argparse
import datetime
import hashlib
import json
import platform
import subprocess
import sys
import tempfile
import time
import types
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
AUTHORS_FILES = ['train.py', 'models.py', 'resnet.py', 'policies.py']
TINY = 1e-30


def extract_authors(git_dir, into):
    """Writes their four files at HEAD of git_dir into `into`; returns the commit."""
    def git(*args):
        result = subprocess.run(['git', '--git-dir', str(git_dir), *args], capture_output=True)
        if result.returncode != 0:
            sys.exit(f'compare_trainer.py: git --git-dir {git_dir} {" ".join(args)} failed: '
                     f'{result.stderr.decode(errors="replace").strip()}')
        return result.stdout
    commit = git('rev-parse', 'HEAD').decode().strip()
    for name in AUTHORS_FILES:
        (into / name).write_bytes(git('show', f'{commit}:{name}'))
    return commit


def import_authors(authors_dir):
    """Imports their train, models, resnet and policies modules from authors_dir."""
    missing = [name for name in AUTHORS_FILES if not (authors_dir / name).is_file()]
    if missing:
        sys.exit(f'compare_trainer.py: {authors_dir} lacks {", ".join(missing)} (their train.py, models.py, '
                 f'resnet.py and policies.py are needed)')
    # Stand-ins, put in sys.modules before their train.py is imported; only its train() is used, which
    # touches neither. `utils` is their helper module, which imports their pybullet environment;
    # torch.utils.tensorboard needs the tensorboard package, which Debian's python3-torch lacks.
    utils_stand_in = types.ModuleType('utils', 'stand-in for the authors\' utils.py (environment helpers)')
    sys.modules['utils'] = utils_stand_in
    tensorboard_stand_in = types.ModuleType('torch.utils.tensorboard', 'stand-in: train() writes no summaries')

    class SummaryWriter:
        def __init__(self, *args, **kwargs):
            raise RuntimeError('the stand-in torch.utils.tensorboard cannot write summaries')
    tensorboard_stand_in.SummaryWriter = SummaryWriter
    sys.modules['torch.utils.tensorboard'] = tensorboard_stand_in
    try:
        import tqdm  # noqa: F401  (train.py imports it at the top)
    except ImportError:
        tqdm_stand_in = types.ModuleType('tqdm', 'stand-in: train() shows no progress bar')
        tqdm_stand_in.tqdm = lambda iterable, **kwargs: iterable
        sys.modules['tqdm'] = tqdm_stand_in
    sys.path.insert(0, str(authors_dir))
    import train
    import models
    import resnet
    import policies
    return train, models, resnet, policies


def file_digests(authors_dir):
    return {name: hashlib.sha256((authors_dir / name).read_bytes()).hexdigest() for name in AUTHORS_FILES}


def run_probe(args, network, out_dir):
    command = [str(args.probe), '--network', network, '--init-seed', str(args.init_seed),
               '--batch-seed', str(args.batch_seed), '--steps', str(args.steps),
               '--batch-size', str(args.batch_size), '--device', 'cpu', '--out', str(out_dir)]
    if args.grad_norm_clipping is not None:
        command += ['--grad-norm-clipping', repr(args.grad_norm_clipping)]
    start = time.monotonic()
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        sys.exit(f'compare_trainer.py: {" ".join(command)} failed ({result.returncode}):\n{result.stderr[-3000:]}')
    print(f'# ours ({network}): {args.steps} steps in {time.monotonic() - start:.1f} s (sam_train_step_probe, '
          f'writing included)', file=sys.stderr)
    return json.loads((out_dir / 'manifest.json').read_text())


def shapes_of(manifest):
    return {p['name']: tuple(p['shape']) for p in manifest['parameters']}


def narrow_to_our_widths(net, resnet, shapes):
    """Their DenseActionSpaceDQN (inside DataParallel) with the stem, stages and head at our widths."""
    import torch.nn as nn
    module = net.module
    trunk = module.resnet18
    stem_channels, input_channels = shapes['resnet18.conv1.weight'][:2]
    trunk.conv1 = nn.Conv2d(input_channels, stem_channels, kernel_size=7, stride=2, padding=3, bias=False)
    trunk.inplanes = stem_channels
    for stage in range(1, 5):
        width = shapes[f'resnet18.layer{stage}.0.conv1.weight'][0]
        setattr(trunk, f'layer{stage}', trunk._make_layer(resnet.BasicBlock, width, 2))
    for name in ['conv1', 'conv2', 'conv3']:
        out_channels, in_channels = shapes[f'{name}.weight'][:2]
        setattr(module, name, nn.Conv2d(in_channels, out_channels, kernel_size=1, stride=1))
    return net


def load_npy_tree(directory, names):
    import numpy as np
    return {name: np.load(directory / f'{name}.npy') for name in names}


def their_batch(train, batch_dir):
    """The probe's batch as their ReplayBuffer.sample gives one: fields of per-transition tuples, states
    as HWC float32 arrays (what their environment returns), next_state None where terminal."""
    import numpy as np
    states = np.load(batch_dir / 'states.npy')
    next_states = np.load(batch_dir / 'next_states.npy')
    nonterminal = np.load(batch_dir / 'nonterminal.npy')
    hwc = lambda s: np.ascontiguousarray(s.transpose(1, 2, 0))  # noqa: E731
    return train.Transition(
        state=tuple(hwc(s) for s in states),
        action=tuple(int(a) for a in np.load(batch_dir / 'actions.npy')),
        reward=tuple(float(r) for r in np.load(batch_dir / 'rewards.npy')),
        ministeps=tuple(float(m) for m in np.load(batch_dir / 'ministeps.npy')),
        next_state=tuple(hwc(s) if keep > 0.5 else None for s, keep in zip(next_states, nonterminal)))


def relative(ours, theirs):
    import numpy as np
    return float(np.max(np.abs(ours.astype(np.float64) - theirs.astype(np.float64)))) / max(
        float(np.max(np.abs(theirs.astype(np.float64)))), TINY)


def compare_network(args, network, authors, work_dir):
    import numpy as np
    import torch
    import torch.optim as optim
    from torchvision import transforms
    train, models, resnet, policies = authors

    probe_dir = work_dir / network
    manifest = run_probe(args, network, probe_dir)
    shapes = shapes_of(manifest)
    names = list(shapes)
    if manifest['momentum'] != 0.9:
        sys.exit(f'compare_trainer.py: our momentum is {manifest["momentum"]}, their main() fixes 0.9')
    cfg = types.SimpleNamespace(
        batch_size=manifest['batch_size'], use_double_dqn=manifest['use_double_dqn'],
        discount_factor=manifest['discount_factor'], grad_norm_clipping=manifest['grad_norm_clipping'],
        learning_rate=manifest['learning_rate'], weight_decay=manifest['weight_decay'],
        num_input_channels=manifest['input_shape'][0], checkpoint_path=None)

    # Their policy's network and transform, without DQNPolicy.__init__ (which would load checkpoints).
    policy = policies.DenseActionSpacePolicy.__new__(policies.DenseActionSpacePolicy)
    policy.cfg = cfg
    policy.device = torch.device('cpu')
    policy.transform = transforms.ToTensor()

    def build():
        net = policy.build_network()
        return narrow_to_our_widths(net, resnet, shapes) if network == 'small' else net
    torch.manual_seed(manifest['init_seed'])  # their random initialisation, compared in scale only
    policy_net = build()
    theirs_shapes = {name[len('module.'):]: tuple(t.shape) for name, t in policy_net.state_dict().items()}
    unused = {'resnet18.fc.weight', 'resnet18.fc.bias'}
    if set(theirs_shapes) - unused != set(shapes) or any(theirs_shapes[n] != shapes[n] for n in shapes):
        differing = sorted(n for n in set(theirs_shapes) | set(shapes)
                           if n not in unused and theirs_shapes.get(n) != shapes.get(n))
        sys.exit(f'compare_trainer.py: their {network} network and ours differ in ' +
                 ', '.join(f'{n} (theirs {theirs_shapes.get(n)}, ours {shapes.get(n)})' for n in differing))
    initial = load_npy_tree(probe_dir / 'parameters_0', names)
    initialisation = compare_initialisation(policy_net, initial) if network == 'paper' else None
    result = policy_net.load_state_dict({f'module.{n}': torch.from_numpy(v) for n, v in initial.items()}, strict=False)
    if set(result.missing_keys) != {f'module.{n}' for n in unused} or result.unexpected_keys:
        sys.exit(f'compare_trainer.py: loading our weights left {result.missing_keys} unset and '
                 f'{result.unexpected_keys} unused')
    policy_net.train()
    fc_before = {n: policy_net.state_dict()[f'module.{n}'].clone() for n in unused}
    # As their main(): the target network a copy of the policy network, in eval mode; their optimizer.
    target_net = build()
    target_net.load_state_dict(policy_net.state_dict())
    target_net.eval()
    optimizer = optim.SGD(policy_net.parameters(), lr=cfg.learning_rate, momentum=0.9, weight_decay=cfg.weight_decay)

    # Observe the gradient norm their train() computes (and discards): the value clip_grad_norm_ returns.
    grad_norms = []
    clip_grad_norm = torch.nn.utils.clip_grad_norm_

    def observed_clip_grad_norm(*clip_args, **clip_kwargs):
        norm = clip_grad_norm(*clip_args, **clip_kwargs)
        grad_norms.append(float(norm))
        return norm
    torch.nn.utils.clip_grad_norm_ = observed_clip_grad_norm

    rows, fixture_steps = [], []
    start = time.monotonic()
    try:
        for step in range(1, manifest['steps'] + 1):
            batch = their_batch(train, probe_dir / f'batch_{step - 1}')
            grad_norms.clear()
            info = train.train(cfg, policy_net, target_net, optimizer, batch, policy.apply_transform)
            theirs = {n[len('module.'):]: t.detach().numpy() for n, t in policy_net.state_dict().items()}
            ours = load_npy_tree(probe_dir / f'parameters_{step}', names)
            worst_name = max(names, key=lambda n: relative(ours[n], theirs[n]))
            our_stats = manifest['step_stats'][step - 1]
            their_loss = float(info['loss'].item())
            rows.append({
                'step': step, 'loss_ours': our_stats['loss'], 'loss_theirs': their_loss,
                'loss_relative': abs(our_stats['loss'] - their_loss) / max(abs(their_loss), TINY),
                'grad_norm_ours': our_stats['grad_norm'], 'grad_norm_theirs': grad_norms[0] if grad_norms else None,
                'parameters_relative': relative(ours[worst_name], theirs[worst_name]), 'worst_tensor': worst_name})
            fixture_steps.append({
                'loss': their_loss, 'grad_norm': grad_norms[0] if grad_norms else None,
                'parameter_sums': {n: float(theirs[n].astype(np.float64).sum()) for n in names},
                'parameter_abs_sums': {n: float(np.abs(theirs[n].astype(np.float64)).sum()) for n in names}})
            print(f'# theirs ({network}): step {step}/{manifest["steps"]}, {time.monotonic() - start:.1f} s',
                  file=sys.stderr)
    finally:
        torch.nn.utils.clip_grad_norm_ = clip_grad_norm
    fc_after = policy_net.state_dict()
    fc_unchanged = all(torch.equal(fc_before[n], fc_after[f'module.{n}']) for n in unused)
    return manifest, rows, fixture_steps, initial, fc_unchanged, initialisation


def compare_initialisation(their_fresh_net, our_initial):
    """Per tensor, the RMS of our initial values and of their freshly built network's (random on both sides,
    so only the scale of each initialisation is compared); tensors of fewer than 256 values are left out."""
    import numpy as np
    rows = []
    for name, tensor in their_fresh_net.state_dict().items():
        name = name[len('module.'):]
        if name not in our_initial or tensor.numel() < 256:
            continue
        rms = lambda v: float(np.sqrt(np.mean(np.square(v.astype(np.float64)))))  # noqa: E731
        ours, theirs = rms(our_initial[name]), rms(tensor.detach().numpy())
        rows.append((name, ours, theirs, ours / theirs))
    return rows


def print_initialisation(rows, tolerance=0.1):
    print('\nInitial weights, RMS per tensor (ours; theirs as their code builds them, another random draw):\n')
    print('| tensor | ours | theirs | ratio |')
    print('|---|---:|---:|---:|')
    for name, ours, theirs, ratio in rows:
        print(f'| `{name}` | {ours:.5f} | {theirs:.5f} | {ratio:.3f} |')
    off = [name for name, _, _, ratio in rows if abs(ratio - 1) > tolerance]
    print(f'\ninitialisation: {len(rows) - len(off)} of {len(rows)} tensors within {tolerance:.0%} of their scale'
          + (f'; off: {", ".join(off)}' if off else ''))


def print_table(network, manifest, rows, tolerance, fc_unchanged):
    print(f'\n### {network} (init seed {manifest["init_seed"]}, batch seed {manifest["batch_seed"]}, '
          f'batch {manifest["batch_size"]}, clipping {manifest["grad_norm_clipping"]}, '
          f'{len(manifest["parameters"])} tensors)\n')
    print('| step | loss ours | loss theirs | loss rel. diff | grad norm ours | grad norm theirs | '
          'max param rel. diff | tensor |')
    print('|---:|---:|---:|---:|---:|---:|---:|---|')
    for r in rows:
        theirs_norm = 'not computed' if r['grad_norm_theirs'] is None else f'{r["grad_norm_theirs"]:.6g}'
        print(f'| {r["step"]} | {r["loss_ours"]:.7g} | {r["loss_theirs"]:.7g} | {r["loss_relative"]:.1e} | '
              f'{r["grad_norm_ours"]:.6g} | {theirs_norm} | {r["parameters_relative"]:.1e} | '
              f'{"`" + r["worst_tensor"] + "`" if r["parameters_relative"] > 0 else "(all equal)"} |')
    worst = max(max(r['loss_relative'], r['parameters_relative']) for r in rows)
    verdict = 'agree' if worst <= tolerance else 'DISAGREE'
    print(f'\n{network}: largest relative difference {worst:.1e} (tolerance {tolerance:g}): {verdict}; '
          f'their unused resnet18.fc {"unchanged" if fc_unchanged else "CHANGED"} by their optimizer')
    return worst <= tolerance


def write_fixture(path, network, manifest, fixture_steps, initial, provenance):
    import numpy as np
    fixture = {
        'what': 'the authors\' train() on the batches of learner/tools/seeded_train_batches.h, from our initial '
                'weights; written by scripts/fidelity/compare_trainer.py --write-fixture',
        'network': network,
        'init_seed': manifest['init_seed'],
        'batch_seed': manifest['batch_seed'],
        'batch_size': manifest['batch_size'],
        'learning_rate': manifest['learning_rate'],
        'momentum': manifest['momentum'],
        'weight_decay': manifest['weight_decay'],
        'discount_factor': manifest['discount_factor'],
        'grad_norm_clipping': manifest['grad_norm_clipping'],
        'use_double_dqn': manifest['use_double_dqn'],
        'provenance': provenance,
        'initial_parameter_sums': {n: float(v.astype(np.float64).sum()) for n, v in initial.items()},
        'steps': fixture_steps,
    }
    Path(path).write_text(json.dumps(fixture, indent=1) + '\n')
    print(f'# wrote {path}', file=sys.stderr)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    source = parser.add_mutually_exclusive_group(required=True)
    source.add_argument('--authors-dir', type=Path, help='folder with their train.py, models.py, resnet.py, policies.py')
    source.add_argument('--authors-git', type=Path, help='their repository\'s git directory (files taken at HEAD)')
    parser.add_argument('--network', nargs='+', choices=['small', 'paper'], default=['small'])
    parser.add_argument('--steps', type=int, default=10)
    parser.add_argument('--init-seed', type=int, default=0)
    parser.add_argument('--batch-seed', type=int, default=0)
    parser.add_argument('--batch-size', type=int, default=32)
    parser.add_argument('--grad-norm-clipping', type=float, help='both sides\' threshold (default: ours, 10)')
    parser.add_argument('--tolerance', type=float, default=1e-5)
    parser.add_argument('--probe', type=Path, default=REPO / 'build/learner/sam_train_step_probe')
    parser.add_argument('--threads', type=int, help='torch.set_num_threads for their side')
    parser.add_argument('--work-dir', type=Path, help='keep the probe\'s files here (default: a temporary folder)')
    parser.add_argument('--write-fixture', type=Path, help='write their figures here (one --network only)')
    args = parser.parse_args()
    if args.write_fixture and len(args.network) != 1:
        parser.error(f'--write-fixture takes one --network, not {len(args.network)} ({" ".join(args.network)})')
    if args.steps < 1:
        parser.error(f'--steps {args.steps}: at least 1')
    if not args.probe.is_file():
        parser.error(f'--probe {args.probe} does not exist (cmake --build build --target sam_train_step_probe)')

    with tempfile.TemporaryDirectory(prefix='compare_trainer_') as temp:
        temp = Path(temp)
        provenance = {}
        if args.authors_git:
            authors_dir = temp / 'authors'
            authors_dir.mkdir()
            provenance['authors_commit'] = extract_authors(args.authors_git, authors_dir)
        else:
            authors_dir = args.authors_dir.resolve()
        provenance['authors_sha256'] = file_digests(authors_dir)
        authors = import_authors(authors_dir)
        import torch
        if args.threads:
            torch.set_num_threads(args.threads)
        provenance.update({'torch': torch.__version__, 'machine': platform.machine(), 'torch_threads':
                           torch.get_num_threads(), 'date': datetime.date.today().isoformat()})
        print(f'# their code: {provenance.get("authors_commit", authors_dir)}; torch {torch.__version__}, '
              f'{torch.get_num_threads()} threads', file=sys.stderr)
        work_dir = args.work_dir.resolve() if args.work_dir else temp / 'probe'
        all_agree = True
        for network in args.network:
            manifest, rows, fixture_steps, initial, fc_unchanged, initialisation = compare_network(
                args, network, authors, work_dir)
            all_agree &= print_table(network, manifest, rows, args.tolerance, fc_unchanged) and fc_unchanged
            if initialisation:
                print_initialisation(initialisation)
            if args.write_fixture:
                write_fixture(args.write_fixture, network, manifest, fixture_steps, initial, provenance)
    sys.exit(0 if all_agree else 1)


if __name__ == '__main__':
    main()
