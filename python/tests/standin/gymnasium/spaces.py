"""Stand-in for gymnasium.spaces: Box only."""

import numpy as np


class Box:
    def __init__(self, low, high, shape, dtype=np.float32):
        self.shape, self.dtype = tuple(shape), np.dtype(dtype)
        self.low = np.full(self.shape, low, self.dtype)
        self.high = np.full(self.shape, high, self.dtype)

    def sample(self):
        return np.random.default_rng().uniform(-1, 1, self.shape).astype(self.dtype)
