"""ocean-bench's task suite and trained agents from Python, in the gymnasium style.

    import ocean_bench
    env = ocean_bench.make("cheetah-multi-vel")
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())

Nothing here needs gymnasium. When gymnasium is importable, Env is a gymnasium.Env, VectorEnv a
gymnasium.vector.VectorEnv, the spaces are gymnasium.spaces.Box, and every family is registered
as "ocean/<family>-v0" (gymnasium.make("ocean/cheetah-multi-vel-v0", stages=3)).

Actions are float32 numpy arrays of the action space's shape, in [-1, 1] (finite values outside
are clipped); any other dtype or shape, or a non-finite value, raises TypeError or ValueError
before the env changes. Tasks are the JSON objects of tasks.json (dicts, or their JSON text).
"""

import functools
import json
import operator
import os
import secrets

import numpy as np

from ocean_bench import _core

try:
    import gymnasium
except ImportError:
    gymnasium = None

__all__ = ["families", "make", "make_vec", "task_sets", "check", "load_agent", "Env", "VectorEnv",
           "Agent", "Box"]

_SEEDS = 2**64  # seeds are uint64
_MAX_ENVS = 65536  # envs of one VectorEnv (the C++ side refuses more, naming num_envs)


def _integer(name, value):
    """`value` as an int (anything with __index__: int, numpy integers), else a TypeError naming
    the argument."""
    try:
        return operator.index(value)
    except TypeError:
        raise TypeError(f"{name} must be an integer, got {value!r}") from None


class Box:
    """A box of float32 values, with gymnasium.spaces.Box's fields: shape, low, high, dtype."""

    def __init__(self, low, high, shape, dtype=np.float32):
        self.shape = tuple(shape)
        self.dtype = np.dtype(dtype)
        self.low = np.full(self.shape, low, self.dtype)
        self.high = np.full(self.shape, high, self.dtype)
        self._rng = np.random.default_rng()

    def seed(self, seed=None):
        """Restarts sample()'s generator from `seed`."""
        self._rng = np.random.default_rng(seed)

    def sample(self):
        """A uniform point of the box (a standard normal along unbounded coordinates)."""
        bounded = np.isfinite(self.low) & np.isfinite(self.high)
        x = self._rng.standard_normal(self.shape)
        x[bounded] = self._rng.uniform(self.low[bounded], self.high[bounded])
        return x.astype(self.dtype)

    def contains(self, x):
        """Whether x has the box's shape and dtype and lies within it."""
        x = np.asarray(x)
        return (x.shape == self.shape and x.dtype == self.dtype and
                bool(np.all((x >= self.low) & (x <= self.high))))

    def __contains__(self, x):
        return self.contains(x)

    def __repr__(self):
        return f"Box({self.low.flat[0]}, {self.high.flat[0]}, {self.shape}, {self.dtype})"


def _box(low, high, shape):
    if gymnasium is not None:
        return gymnasium.spaces.Box(low=low, high=high, shape=shape, dtype=np.float32)
    return Box(low, high, shape)


def _params(params):
    try:
        return json.dumps(params)
    except TypeError as e:
        raise TypeError(f"task parameters must be JSON values: {e}") from None


def _task_json(task):
    return task if isinstance(task, str) else json.dumps(task)


def _check_options(options, allowed):
    options = {} if options is None else options
    unknown = sorted(set(options) - set(allowed))
    if unknown:
        raise ValueError(f"unknown reset option {unknown[0]!r} (known: {', '.join(allowed)})")
    return options


class _Seeds:
    """Episode seeds as gymnasium draws them: reset(seed=s) uses s, each later reset() the next
    one; before any seed, a random one."""

    def __init__(self):
        self._seed = None

    def next(self, seed):
        if seed is not None:
            if not 0 <= int(seed) < _SEEDS:
                raise ValueError(f"seed must be in [0, 2**64), got {seed}")
            self._seed = int(seed)
        elif self._seed is None:
            self._seed = secrets.randbits(63)
        else:
            self._seed = (self._seed + 1) % _SEEDS
        return self._seed


def families():
    """Every task family at its default parameters: name, obs_dim, act_dim, max_steps, stages,
    train_tasks, test_tasks, description, params and choices: the keys recorded only when given
    (switch_times, physics), each with its values, the default first (as `ocean tasks` lists
    them)."""
    return json.loads(_core.task_table())


def check(family, seed=0, tasks=None, **params):
    """The env checker (as `ocean check`) on the family's train and test tasks of `seed`, the
    first `tasks` of each (default all): determinism, finite values, action clipping and
    rejection, the goal schedule, the time limit. Returns how many tasks passed; raises
    RuntimeError naming the check that failed, ValueError for a bad family or parameter."""
    seed = _integer("seed", seed)
    if not 0 <= seed < _SEEDS:
        raise ValueError(f"seed must be in [0, 2**64), got {seed}")
    limit = -1 if tasks is None else _integer("tasks", tasks)
    if tasks is not None and limit < 1:
        raise ValueError(f"tasks must be a positive number, got {tasks}")
    return _core.check(family, seed, limit, _params(params))


def task_sets(family, seed, **params):
    """The family's fixed train/test tasks for `seed`, as `ocean train` draws them for a run with
    that seed and task_params (the JSON of its tasks.json): {"train": [...], "test": [...]}."""
    seed = _integer("seed", seed)
    if not 0 <= seed < _SEEDS:
        raise ValueError(f"seed must be in [0, 2**64), got {seed}")
    return json.loads(_core.task_sets(family, seed, _params(params)))


_EnvBase = gymnasium.Env if gymnasium is not None else object


class Env(_EnvBase):
    """One env of a family (ocean_bench.make). It runs the family's first train task of seed 0
    until reset(options={"task": task}) names another. info carries the stage (the active
    sub-task), its goal, the step's shaped reward (what an RL learner trains on) and the episode
    and schedule step counters."""

    metadata = {"render_modes": []}
    render_mode = None

    def __init__(self, family, render_mode=None, **params):
        if render_mode is not None:
            raise ValueError(f"ocean_bench envs do not render (render_mode={render_mode!r})")
        self._env = _core.Env(family, _params(params))
        self.family = family
        self.params = json.loads(self._env.params)  # every parameter, defaults filled in
        self.max_episode_steps = self._env.max_steps
        self.observation_space = _box(-np.inf, np.inf, (self._env.obs_dim,))
        self.action_space = _box(-1.0, 1.0, (self._env.act_dim,))
        self._seeds = _Seeds()

    @property
    def task(self):
        """The task this env runs (a tasks.json entry)."""
        return json.loads(self._env.task)

    def reset(self, *, seed=None, options=None):
        """(obs, info) of a new episode. options={"task": task} switches to that task (its
        schedule restarts)."""
        options = _check_options(options, ["task"])
        if gymnasium is not None:
            super().reset(seed=seed)
        if "task" in options:
            self._env.set_task(_task_json(options["task"]))
        return self._env.reset(self._seeds.next(seed))

    def step(self, action):
        """(obs, reward, terminated, truncated, info) of one step under `action`."""
        return self._env.step(action)

    def close(self):
        pass


_VectorBase = gymnasium.vector.VectorEnv if gymnasium is not None else object


def _same_step():
    mode = getattr(getattr(gymnasium, "vector", None), "AutoresetMode", None)
    return mode.SAME_STEP if mode is not None else "same-step"


class VectorEnv(_VectorBase):
    """num_envs envs of a family stepped together on `threads` threads with the GIL released
    (ocean_bench.make_vec). Env i starts on train task i mod (train tasks) of seed 0.

    reset and step return the same read-only arrays every call, rewritten in place by the next
    call (copy what you keep): obs (N, obs_dim) is the C++ batch's own buffer, rewards (N),
    terminated (N) and truncated (N) the step's values; actions (N, act_dim) are read in place.
    Auto-reset follows gymnasium's same-step mode (gymnasium 1.x defaults to next-step): an env
    whose episode ended is reset within the step, obs holds its new first observation, and
    info["final_obs"][i] (with info["_final_obs"][i] True) the last observation of the episode
    that ended; rewards, terminated and truncated are the ended episode's last step's. info also
    holds each env's stage and goal (N) and (N, goal_dim). Env i is reset with seed + i, its
    k-th auto-reset with seed + i + N k."""

    metadata = {"render_modes": [], "autoreset_mode": _same_step()}
    render_mode = None

    def __init__(self, family, num_envs, threads=2, render_mode=None, **params):
        if render_mode is not None:
            raise ValueError(f"ocean_bench envs do not render (render_mode={render_mode!r})")
        num_envs, threads = _integer("num_envs", num_envs), _integer("threads", threads)
        # Checked here too, so that a huge Python int names its argument (not an overflow).
        if not 1 <= num_envs <= _MAX_ENVS:
            raise ValueError(f"num_envs must be >= 1 and <= {_MAX_ENVS}, got {num_envs}")
        if not 1 <= threads <= 64:
            raise ValueError(f"threads must be >= 1 and <= 64 (as ocean train's), got {threads}")
        self._batch = _core.BatchEnv(family, num_envs, threads, _params(params))
        self.family = family
        self.params = json.loads(self._batch.params)
        self.num_envs = self._batch.num_envs
        self.max_episode_steps = self._batch.max_steps
        n, obs_dim, act_dim = self.num_envs, self._batch.obs_dim, self._batch.act_dim
        self.single_observation_space = _box(-np.inf, np.inf, (obs_dim,))
        self.single_action_space = _box(-1.0, 1.0, (act_dim,))
        self.observation_space = _box(-np.inf, np.inf, (n, obs_dim))
        self.action_space = _box(-1.0, 1.0, (n, act_dim))
        v = self._batch.views()
        self._obs, self._rewards = v["obs"], v["rewards"]
        self._terminated, self._truncated = v["terminated"], v["truncated"]
        self._info = {"stage": v["stage"], "goal": v["goal"], "final_obs": v["final_obs"],
                      "_final_obs": v["ended"]}
        self._seeds = _Seeds()

    def reset(self, *, seed=None, options=None):
        """(obs, info) after resetting every env. options={"task": task} puts every env on that
        task, {"tasks": [task_0, ..., task_N-1]} env i on task_i."""
        options = _check_options(options, ["task", "tasks"])
        if "task" in options:
            tasks = [options["task"]] * self.num_envs
        else:
            tasks = options.get("tasks")
        if tasks is not None:
            if len(tasks) != self.num_envs:
                raise ValueError(f"options['tasks']: {len(tasks)} tasks for {self.num_envs} envs")
            for i, task in enumerate(tasks):
                self._batch.set_task(i, _task_json(task))
        self._batch.reset(self._seeds.next(seed))
        return self._obs, {"stage": self._info["stage"], "goal": self._info["goal"]}

    def step(self, actions):
        """(obs, rewards, terminated, truncated, info) of one step of every env."""
        self._batch.step(actions)
        return self._obs, self._rewards, self._terminated, self._truncated, dict(self._info)

    def close(self, **kwargs):
        pass


def make(family, **params):
    """The env of a task family (see families()) with the given parameters."""
    return Env(family, **params)


def make_vec(family, n, threads=2, **params):
    """A vector env of n envs (1 to 65536) of a family on `threads` threads (1 to 64)."""
    return VectorEnv(family, n, threads, **params)


class Agent:
    """A run's trained agent (load_agent): the MetaAgent the harness drives, with its own action
    generator. Replaying `ocean eval` needs seed(eval_seed), the env seeds from next_env_seed()
    and the protocol of python/examples/replay_eval.py."""

    def __init__(self, checkpoint):
        self._agent = _core.Agent(os.fspath(checkpoint))
        self.config = json.loads(self._agent.config)  # the run's config.json
        self.task_sets = json.loads(self._agent.task_sets)  # the run's tasks.json
        self.iteration = self._agent.iteration  # iterations trained
        self.eval_seed = self._agent.eval_seed  # the seed `ocean eval` evaluates with

    def make_env(self):
        """An env of the run's task family and parameters."""
        return make(self.config["task"], **self.task_sets["test"][0]["params"])

    def seed(self, seed):
        """Restarts the agent's generator (z samples, stochastic actions) from `seed`, and the
        env seeds of next_env_seed() at those of an evaluation seeded by `seed`."""
        self._agent.seed(int(seed))

    def next_env_seed(self):
        """The seed of the next env reset of the evaluation seeded by the last seed() call
        (eval_seed before any): `ocean eval`'s k-th reset at the k-th call."""
        return self._agent.next_env_seed()

    def reset_belief(self):
        """Belief back to the prior for a new task; the online context is emptied."""
        self._agent.reset_belief()

    def start_trajectory(self):
        """Starts a trajectory: draws z from the current belief."""
        self._agent.start_trajectory()

    def act(self, obs, deterministic=True):
        """The action (float32, act_dim) for obs: the policy's mode, or a sample."""
        return self._agent.act(obs, deterministic)

    def observe(self, obs, action, reward, next_obs, terminal=False):
        """Records a transition of the current trajectory (the online belief update)."""
        self._agent.observe(obs, action, float(reward), next_obs, bool(terminal))

    def infer_posterior(self):
        """Sets the global posterior from the context observed since reset_belief()."""
        self._agent.infer_posterior()


def load_agent(checkpoint):
    """The trained agent of a run: a checkpoint.bin or its run folder."""
    return Agent(checkpoint)


def _register():
    for name in _core.family_names():
        env_id = f"ocean/{name}-v0"
        if env_id not in gymnasium.registry:
            gymnasium.register(id=env_id, entry_point=functools.partial(Env, name),
                               vector_entry_point=functools.partial(VectorEnv, name))


if gymnasium is not None:
    _register()
