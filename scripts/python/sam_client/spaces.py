"""Box, Discrete and MultiDiscrete: gymnasium.spaces' own where Gymnasium is installed, else
minimal stand-ins with the same constructor, attributes (shape, dtype, low, high, n, nvec, start),
seed(), sample() and contains(); batch_space(space, n) as gymnasium.vector.utils.batch_space
(a Box gains a leading axis of n, a Discrete becomes a MultiDiscrete of n)."""
from __future__ import annotations

from typing import Any, Optional, Sequence

import numpy as np

try:
    import gymnasium as _gymnasium
    from gymnasium.spaces import Box, Discrete, MultiDiscrete  # noqa: F401
    from gymnasium.vector.utils import batch_space  # noqa: F401
    HAVE_GYMNASIUM = True
except ImportError:
    _gymnasium = None
    HAVE_GYMNASIUM = False

    class _Space:
        def __init__(self, shape, dtype, seed):
            self.shape = tuple(shape)
            self.dtype = np.dtype(dtype)
            self._np_random = None
            if seed is not None:
                self.seed(seed)

        @property
        def np_random(self) -> np.random.Generator:
            if self._np_random is None:
                self.seed()
            return self._np_random

        def seed(self, seed: Optional[int] = None):
            self._np_random = np.random.default_rng(seed)
            return [seed]

        def __contains__(self, x: Any) -> bool:
            return self.contains(x)

    class Box(_Space):  # type: ignore[no-redef]
        """Values in [low, high] (either may be infinite), of one shape and dtype."""

        def __init__(self, low, high, shape: Optional[Sequence[int]] = None, dtype=np.float32,
                     seed: Optional[int] = None):
            if shape is None:
                shape = np.shape(low) if np.ndim(low) else np.shape(high)
            super().__init__(shape, dtype, seed)
            self.low = np.broadcast_to(np.asarray(low, dtype=self.dtype), self.shape).copy()
            self.high = np.broadcast_to(np.asarray(high, dtype=self.dtype), self.shape).copy()

        def sample(self) -> np.ndarray:
            low, high, rng = self.low.astype(np.float64), self.high.astype(np.float64), self.np_random
            out = np.empty(self.shape)
            both, lower, upper = np.isfinite(low) & np.isfinite(high), np.isfinite(low), np.isfinite(high)
            neither = ~lower & ~upper
            out[neither] = rng.normal(size=neither.sum())
            only_low, only_high = lower & ~upper, upper & ~lower
            out[only_low] = low[only_low] + rng.exponential(size=only_low.sum())
            out[only_high] = high[only_high] - rng.exponential(size=only_high.sum())
            out[both] = rng.uniform(low[both], high[both])
            return out.astype(self.dtype)

        def contains(self, x: Any) -> bool:
            x = np.asarray(x)
            return (x.shape == self.shape and np.can_cast(x.dtype, self.dtype)
                    and bool(np.all(x >= self.low)) and bool(np.all(x <= self.high)))

        def __repr__(self) -> str:
            return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"

    class Discrete(_Space):  # type: ignore[no-redef]
        """The integers start, ..., start + n - 1."""

        def __init__(self, n: int, seed: Optional[int] = None, start: int = 0):
            super().__init__((), np.int64, seed)
            self.n = int(n)
            self.start = int(start)

        def sample(self) -> np.int64:
            return np.int64(self.start + self.np_random.integers(self.n))

        def contains(self, x: Any) -> bool:
            if isinstance(x, (bool, np.bool_)):
                return False
            if isinstance(x, (int, np.integer)) or (isinstance(x, np.ndarray) and x.shape == ()
                                                     and np.issubdtype(x.dtype, np.integer)):
                return self.start <= int(x) < self.start + self.n
            return False

        def __repr__(self) -> str:
            return f"Discrete({self.n})" if self.start == 0 else f"Discrete({self.n}, start={self.start})"


    class MultiDiscrete(_Space):  # type: ignore[no-redef]
        """An integer array; element k in start[k], ..., start[k] + nvec[k] - 1."""

        def __init__(self, nvec, dtype=np.int64, seed: Optional[int] = None, start=None):
            self.nvec = np.asarray(nvec, dtype=dtype)
            self.start = np.zeros_like(self.nvec) if start is None else np.asarray(start, dtype=dtype)
            super().__init__(self.nvec.shape, dtype, seed)

        def sample(self) -> np.ndarray:
            return (self.start + self.np_random.integers(self.nvec)).astype(self.dtype)

        def contains(self, x: Any) -> bool:
            x = np.asarray(x)
            return (x.shape == self.shape and np.issubdtype(x.dtype, np.integer)
                    and bool(np.all(x >= self.start)) and bool(np.all(x < self.start + self.nvec)))

        def __repr__(self) -> str:
            return f"MultiDiscrete({self.nvec})"

    def batch_space(space, n: int = 1):
        """n copies of space as one space: Box -> Box with a leading axis of n, Discrete ->
        MultiDiscrete([space.n] * n)."""
        if isinstance(space, Box):
            return Box(np.broadcast_to(space.low, (n, *space.shape)), np.broadcast_to(space.high, (n, *space.shape)),
                       shape=(n, *space.shape), dtype=space.dtype)
        if isinstance(space, Discrete):
            return MultiDiscrete(np.full(n, space.n), dtype=space.dtype, start=np.full(n, space.start))
        raise TypeError(f"batch_space takes a Box or a Discrete, not {type(space).__name__}")
