"""The per-action record both simulations write for the fidelity comparison, and the statistics
computed from a list of them, the same way for both (scripts/fidelity/compare.py prints them)."""
import math
import statistics

# Every field of a step record (authors_env.py and our sam_fidelity_probe write the same ones).
STEP_FIELDS = {
    'env': 'room preset',
    'action': 'the action index',
    'collision': 'the action ended on contact with a wall, fillet, column or divider',
    'distance_m': 'distance credited to the step by the authors\' rule (a collision drops the last segment)',
    'physics_steps': 'physics steps the action took, settling included',
    'cube_displacement_m': 'sum over the cubes in play before and after of their planar displacement',
    'cubes': 'cubes delivered by the step',
    'nonmovement': 'credited distance < 5 mm and turn < 1 degree',
    'reward': 'reward of the step',
    'done': 'the episode ended',
    'step_ms': 'wall-clock time of the step',
    'step_cpu_ms': 'process CPU time of the step',
    'robot_after': 'robot pose after the step [x_m, y_m, heading_rad]',
}


def check_step_record(record):
    missing = [field for field in STEP_FIELDS if field not in record]
    if missing:
        raise ValueError(f'step record lacks {missing}; a record has {sorted(STEP_FIELDS)}')


def percentile(values, q):
    ordered = sorted(values)
    if not ordered:
        return float('nan')
    position = (len(ordered) - 1) * q / 100
    low, high = math.floor(position), math.ceil(position)
    return ordered[low] + (ordered[high] - ordered[low]) * (position - low)


def per_action_se_by_episode(records, field):
    """Standard error of the mean of `field` per action (a flag or a count), with the episodes as
    independent clusters: the events of one episode come in runs (a robot wedged in a column fails
    to move for dozens of actions), so the binomial standard error understates the noise. Records
    without an 'episode' field count as one episode each."""
    episodes = {}
    for i, r in enumerate(records):
        key = r.get('episode', ('action', i))
        actions, total = episodes.get(key, (0, 0.0))
        episodes[key] = (actions + 1, total + float(r[field]))
    n = len(records)
    m = len(episodes)
    if m < 2:
        return float('nan')
    mean = sum(total for _, total in episodes.values()) / n
    spread = sum((total - mean * actions) ** 2 for actions, total in episodes.values())
    return math.sqrt(m / (m - 1) * spread) / n


def summarize(records):
    """The statistics table of the physics comparison, from step records of one room."""
    n = len(records)
    free = [r for r in records if not r['collision']]
    cubes = [r['cubes'] for r in records]
    physics = [r['physics_steps'] for r in records]
    cubes_per_100 = 100 * sum(cubes) / n
    # Standard error of cubes per 100 steps, from the per-step counts.
    cubes_se = 100 * statistics.stdev(cubes) / math.sqrt(n) if n > 1 else float('nan')
    return {
        'actions': n,
        'collision_rate': sum(r['collision'] for r in records) / n,
        'distance_per_free_step_m': statistics.fmean(r['distance_m'] for r in free) if free else float('nan'),
        'physics_steps_mean': statistics.fmean(physics),
        'physics_steps_median': percentile(physics, 50),
        'physics_steps_p90': percentile(physics, 90),
        'cube_displacement_per_step_m': statistics.fmean(r['cube_displacement_m'] for r in records),
        'cubes_per_100_steps': cubes_per_100,
        'cubes_per_100_steps_se': cubes_se,
        'nonmovement_rate': sum(r['nonmovement'] for r in records) / n,
        # The same three rates' standard errors with episodes as clusters (per_action_se_by_episode).
        'collision_rate_se_episodes': per_action_se_by_episode(records, 'collision'),
        'cubes_per_100_steps_se_episodes': 100 * per_action_se_by_episode(records, 'cubes'),
        'nonmovement_rate_se_episodes': per_action_se_by_episode(records, 'nonmovement'),
        'median_step_ms': percentile([r['step_ms'] for r in records], 50),
        'median_step_cpu_ms': percentile([r['step_cpu_ms'] for r in records], 50),
    }


def wedged_starts(records, actions=3):
    """Episodes whose first `actions` actions all fail to move the robot, over episodes with that many.
    Reads `random` records, whose 'episode' field counts the run's episodes from 0 (with
    --episode-actions K, each episode is at most K actions)."""
    by_episode = {}
    for r in records:
        by_episode.setdefault(r['episode'], []).append(r)
    long_enough = [steps[:actions] for steps in by_episode.values() if len(steps) >= actions]
    wedged = sum(all(step['nonmovement'] for step in steps) for steps in long_enough)
    return wedged, len(long_enough)
