"""The spaces of twin.Env, with Gymnasium's attribute names (shape, dtype, low, high,
sample(), contains()); where gymnasium can be imported, its own Box and Tuple."""

import numpy as np

try:
    import gymnasium as _gym

    Box = _gym.spaces.Box
    Tuple = _gym.spaces.Tuple
except ImportError:
    _gym = None

    class Box:
        """Values in [low, high] of one shape and dtype."""

        def __init__(self, low, high, shape=None, dtype=np.float64, seed=None):
            self.dtype = np.dtype(dtype)
            shape = tuple(shape) if shape is not None else np.shape(low)
            self.shape = shape
            self.low = np.broadcast_to(np.asarray(low, dtype=self.dtype), shape).copy()
            self.high = np.broadcast_to(np.asarray(high, dtype=self.dtype), shape).copy()
            self._rng = np.random.default_rng(seed)

        def seed(self, seed=None):
            """Seeds sample()'s generator."""
            self._rng = np.random.default_rng(seed)
            return [seed]

        def sample(self):
            """Uniform where both bounds are finite, else normal (or exponential past one bound)."""
            if self.dtype.kind in "ui":
                return self._rng.integers(self.low, self.high, endpoint=True, dtype=self.dtype)
            low, high = self.low.astype(float), self.high.astype(float)
            out = self._rng.normal(size=self.shape)
            both = np.isfinite(low) & np.isfinite(high)
            out[both] = self._rng.uniform(low[both], high[both])
            below = np.isfinite(low) & ~np.isfinite(high)
            out[below] = low[below] + self._rng.exponential(size=self.shape)[below]
            above = ~np.isfinite(low) & np.isfinite(high)
            out[above] = high[above] - self._rng.exponential(size=self.shape)[above]
            return out.astype(self.dtype)

        def contains(self, x):
            x = np.asarray(x)
            return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

        def __contains__(self, x):
            return self.contains(x)

        def __repr__(self):
            return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"

    class Tuple:
        """A tuple of spaces."""

        def __init__(self, spaces, seed=None):
            self.spaces = tuple(spaces)
            self.shape = None
            self.dtype = None

        def sample(self):
            return tuple(s.sample() for s in self.spaces)

        def contains(self, x):
            return len(x) == len(self.spaces) and all(s.contains(v) for s, v in zip(self.spaces, x))

        def __contains__(self, x):
            return self.contains(x)

        def __repr__(self):
            return f"Tuple({', '.join(map(repr, self.spaces))})"
