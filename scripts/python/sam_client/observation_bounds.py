"""The range of each state channel, from the instance's spec (its channel names) and its resolved
config (room size, channel scales): the bounds of SamEnv's and SamVectorEnv's observation space.

The channels (docs/SIMULATION.md, "State channels, in order"):

| channel | values | bounds |
| --- | --- | --- |
| overhead_map | class / 8 of the surface seen at a pixel: 0 unseen, 1 floor, 2 obstacle, 3 receptacle, 4 cube, 5 robot | [0, 5/8] |
| robot | the robot's disk | [0, 1] |
| shortest_path_from_robot, shortest_path_to_receptacle | path metres / sqrt(2) x scale, crop minimum shifted to 0 | [0, scale x rows x cols / 96] |
| distance_to_receptacle | straight-line metres / sqrt(2) x scale, crop minimum shifted to 0 | [0, scale x map diagonal / sqrt(2)] |
| position_x, position_y | robot-frame offset of the pixel (metres, within the 1 m crop) x scale | [-scale / 2, scale / 2] |

rows x cols is the simulation's map grid (the room plus a margin of 96 sqrt(2) pixels, each side
rounded up to even): a shortest path visits each of its pixels at most once, a move is at most
sqrt(2) pixels, so no path is longer. That bound holds for every layout and is far above what a
room gives in practice (SmallEmpty, 184 x 232 pixels: 111 at scale 0.25, where its crops stay
below 1). A channel this
module does not know (a server of a later protocol) gets (-inf, inf).
"""
from __future__ import annotations

import math
from typing import Dict, Sequence, Tuple

import numpy as np

PIXELS_PER_METRE = 96.0
CROP_SIZE_PX = 96
CROP_WIDTH_M = 1.0
HIGHEST_OVERHEAD_CLASS = 5  # ObjectClass::kRobot (server/sim/constants.h)


def _map_grid(room_length_m: float, room_width_m: float) -> Tuple[int, int]:
    """(rows, cols) of the simulation's map, as MapGeometry computes them (server/sim/grid.h)."""
    def round_up_to_even(value: float) -> int:
        return int(2.0 * math.ceil(value / 2.0))
    margin_px = CROP_SIZE_PX * math.sqrt(2.0)
    return (round_up_to_even(room_width_m * PIXELS_PER_METRE + margin_px),
            round_up_to_even(room_length_m * PIXELS_PER_METRE + margin_px))


def channel_ranges(channel_names: Sequence[str], config) -> Dict[str, Tuple[float, float]]:
    """{channel name: (low, high)} for an instance's channels; config is its resolved
    sam.v1.EnvConfig (CreateEnvResponse.config: every knob set)."""
    rows, cols = _map_grid(config.room_length, config.room_width)
    crop_diagonal_m = math.sqrt(2.0) * CROP_WIDTH_M
    longest_path_px = math.sqrt(2.0) * rows * cols
    map_diagonal_m = math.hypot(rows, cols) / PIXELS_PER_METRE
    known = {
        "overhead_map": (0.0, HIGHEST_OVERHEAD_CLASS / 8.0),
        "robot": (0.0, 1.0),
        "shortest_path_from_robot":
            (0.0, config.shortest_path_channel_scale * longest_path_px / (PIXELS_PER_METRE * crop_diagonal_m)),
        "shortest_path_to_receptacle":
            (0.0, config.shortest_path_channel_scale * longest_path_px / (PIXELS_PER_METRE * crop_diagonal_m)),
        "distance_to_receptacle":
            (0.0, config.distance_to_receptacle_channel_scale * map_diagonal_m / crop_diagonal_m),
        "position_x": (-config.position_channel_scale * CROP_WIDTH_M / 2, config.position_channel_scale * CROP_WIDTH_M / 2),
        "position_y": (-config.position_channel_scale * CROP_WIDTH_M / 2, config.position_channel_scale * CROP_WIDTH_M / 2),
    }
    return {name: known.get(name, (-math.inf, math.inf)) for name in channel_names}


def observation_bounds(shape: Sequence[int], channel_names: Sequence[str], config) -> Tuple[np.ndarray, np.ndarray]:
    """(low, high), float32 arrays of `shape` (C, H, W): each channel's range over its pixels,
    rounded outwards to float32 so that every float32 value of the channel lies inside."""
    channels, height, width = shape
    if len(channel_names) != channels:
        raise ValueError(f"the spec names {len(channel_names)} channels ({', '.join(channel_names)}) "
                         f"for an observation of {channels}")
    ranges = channel_ranges(channel_names, config)
    low = np.array([ranges[name][0] for name in channel_names], dtype=np.float64)
    high = np.array([ranges[name][1] for name in channel_names], dtype=np.float64)
    low32 = np.where(low.astype(np.float32) > low, np.nextafter(low.astype(np.float32), np.float32(-np.inf)),
                     low.astype(np.float32)).astype(np.float32)
    high32 = np.where(high.astype(np.float32) < high, np.nextafter(high.astype(np.float32), np.float32(np.inf)),
                      high.astype(np.float32)).astype(np.float32)
    return (np.broadcast_to(low32[:, None, None], (channels, height, width)).copy(),
            np.broadcast_to(high32[:, None, None], (channels, height, width)).copy())
