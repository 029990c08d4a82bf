"""A minimal stand-in for gymnasium (not gymnasium): only the names ocean_bench uses, so that
python/gymnasium_test.py can test the with-gymnasium path where gymnasium cannot be installed
(Debian 12 has no package). It follows gymnasium 1.x's documented API for these names."""

import numpy as np

from gymnasium import spaces, vector

registry = {}


class Env:
    """gymnasium.Env: reset(seed=...) seeds np_random."""

    metadata = {"render_modes": []}
    np_random = None

    def reset(self, *, seed=None, options=None):
        if seed is not None or self.np_random is None:
            self.np_random = np.random.default_rng(seed)


class EnvSpec:
    def __init__(self, id, entry_point, vector_entry_point, kwargs):
        self.id, self.entry_point = id, entry_point
        self.vector_entry_point, self.kwargs = vector_entry_point, kwargs


def register(id, entry_point, vector_entry_point=None, kwargs=None):
    if id in registry:
        raise ValueError(f"{id} registered twice")
    registry[id] = EnvSpec(id, entry_point, vector_entry_point, kwargs or {})


def make(id, **kwargs):
    spec = registry[id]
    return spec.entry_point(**{**spec.kwargs, **kwargs})


def make_vec(id, num_envs=1, vectorization_mode="vector_entry_point", **kwargs):
    assert vectorization_mode == "vector_entry_point", "the stand-in has no other mode"
    spec = registry[id]
    return spec.vector_entry_point(num_envs=num_envs, **{**spec.kwargs, **kwargs})
