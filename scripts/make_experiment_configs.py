#!/usr/bin/python3
"""Writes config/experiments/: one YAML per experiment of the paper's Tables I-IV for each of the
four environments, in the authors' format (every key spelled out, sorted). Re-run after changing
a default; the files are committed so runs never depend on this script."""
import pathlib
import sys

import yaml

ENVIRONMENTS = {
    'small_empty': dict(room_length=1.0, room_width=0.5, num_cubes=10, obstacle_config='small_empty'),
    'small_columns': dict(room_length=1.0, room_width=0.5, num_cubes=10, obstacle_config='small_columns'),
    'large_columns': dict(room_length=1.0, room_width=1.0, num_cubes=20, obstacle_config='large_columns'),
    'large_divider': dict(room_length=1.0, room_width=1.0, num_cubes=20, obstacle_config='large_divider'),
}

BASE = dict(
    # learner
    batch_size=32, checkpoint_freq=1000, discount_factor=0.99, exploration_timesteps=6000,
    final_exploration=0.01, grad_norm_clipping=10, learning_rate=0.01, learning_starts=1000,
    num_input_channels=4, policy_type='dense_action_space', replay_buffer_size=10000,
    target_update_freq=1000, total_timesteps=60000, use_double_dqn=True, weight_decay=0.0001,
    # run bookkeeping (filled in by the authors' scripts; --out wins in ours)
    checkpoint_dir=None, checkpoint_path=None, checkpoints_dir='checkpoints', log_dir=None,
    logs_dir='logs', model_path=None, run_name=None,
    # environment
    collision_penalty=0.25, distance_to_receptacle_channel_scale=0.25, fixed_step_size=None,
    inactivity_cutoff=100, ministep_size=0.25, nonmovement_penalty=0.25, partial_rewards_scale=2.0,
    position_channel_scale=0.25, random_seed=None, shortest_path_channel_scale=0.25,
    steering_commands_num_turns=4, use_distance_to_receptacle_channel=False,
    use_position_channel=False, use_shortest_path_channel=True, use_shortest_path_movement=True,
    use_shortest_path_partial_rewards=True, use_shortest_path_to_receptacle_channel=True,
    use_steering_commands=False,
)

NO_SP_COMPONENTS = dict(
    use_distance_to_receptacle_channel=True, use_shortest_path_channel=False,
    use_shortest_path_movement=False, use_shortest_path_partial_rewards=False,
    use_shortest_path_to_receptacle_channel=False)
STEERING = dict(policy_type='steering_commands', use_steering_commands=True, steering_commands_num_turns=18,
                fixed_step_size=0.25, use_position_channel=True)

# (folder, suffix, changes from base); num_input_channels is derived from the channel keys.
EXPERIMENTS = [
    ('base', '', {}),
    ('fixed-step-size', 'fixed_step_size', dict(fixed_step_size=0.25)),
    ('no-partial-rewards', 'no_partial_rewards', dict(partial_rewards_scale=0)),
    ('shortest-path-ablations', 'no_sp_movement', dict(use_shortest_path_movement=False)),
    ('shortest-path-ablations', 'no_sp_from_agent', dict(use_shortest_path_channel=False)),
    ('shortest-path-ablations', 'no_sp_to_receptacle',
     dict(use_distance_to_receptacle_channel=True, use_shortest_path_to_receptacle_channel=False)),
    ('shortest-path-ablations', 'no_sp_in_rewards', dict(use_shortest_path_partial_rewards=False)),
    ('shortest-path-ablations', 'no_sp_components', NO_SP_COMPONENTS),
    ('steering-commands', 'steering_commands', STEERING),
    ('steering-commands', 'steering_commands-no_sp_components', {**STEERING, **NO_SP_COMPONENTS}),
]


def channels(cfg):
    return (2 + cfg['use_distance_to_receptacle_channel'] + cfg['use_shortest_path_to_receptacle_channel']
            + cfg['use_shortest_path_channel'] + 2 * cfg['use_position_channel'])


def main(root):
    out = pathlib.Path(root) / 'config' / 'experiments'
    count = 0
    for env_name, env in ENVIRONMENTS.items():
        for folder, suffix, changes in EXPERIMENTS:
            cfg = {**BASE, **env, **changes}
            cfg['num_input_channels'] = channels(cfg)
            cfg['experiment_name'] = env_name + ('-' + suffix if suffix else '')
            path = out / folder / (cfg['experiment_name'] + '.yml')
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(yaml.safe_dump(dict(sorted(cfg.items())), default_flow_style=False))
            count += 1
    print('wrote {} experiment files under {}'.format(count, out))


if __name__ == '__main__':
    main(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parent.parent)
