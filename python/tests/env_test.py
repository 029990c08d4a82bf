"""Tests of ocean_bench's envs without gymnasium: spaces, seeds, info, task switching, the vector
env against the single env byte for byte (auto-reset included), views without copies, and the
error cases. Run by ctest (PYTHONPATH=build/python)."""

import sys
import unittest

sys.modules["gymnasium"] = None  # this file tests the path without gymnasium, even where it exists

import numpy as np  # noqa: E402

import ocean_bench  # noqa: E402

FAMILY = "cheetah-multi-vel"
PARAMS = {"max_steps": 30, "stages": 3, "jitter": 2}  # short episodes with every stage


def actions(n, act_dim, seed=0):
    return np.random.default_rng(seed).uniform(-1.2, 1.2, (n, act_dim)).astype(np.float32)


def rollout(env, seed, acts, task=None):
    """(obs, reward, terminated, truncated, stage) of each step of one episode, as bytes."""
    obs, info = env.reset(seed=seed, options=None if task is None else {"task": task})
    out = [obs.tobytes()]
    for a in acts:
        obs, r, term, trunc, info = env.step(a)
        out.append((obs.tobytes(), np.float32(r).tobytes(), term, trunc, info["stage"]))
        if term or trunc:
            break
    return out


class EnvTest(unittest.TestCase):
    def test_no_gymnasium(self):
        self.assertIsNone(ocean_bench.gymnasium)
        self.assertIs(ocean_bench.Env.__mro__[1], object)

    def test_families_list_dims_and_parameters(self):
        rows = {f["name"]: f for f in ocean_bench.families()}
        self.assertIn(FAMILY, rows)
        for name in ("point-robot", "cheetah-vel", FAMILY):
            env = ocean_bench.make(name)
            self.assertEqual(env.observation_space.shape, (rows[name]["obs_dim"],))
            self.assertEqual(env.action_space.shape, (rows[name]["act_dim"],))
            self.assertEqual(env.max_episode_steps, rows[name]["max_steps"])
            self.assertEqual(env.params, rows[name]["params"])
        # The keys recorded only when given, with their values, the default first.
        self.assertEqual(rows["cheetah-vel"]["choices"]["physics"], ["box2d", "mujoco"])
        self.assertEqual(rows["point-robot"]["choices"], {})
        self.assertEqual(rows[FAMILY]["choices"]["switch_times"], ["per-task", "per-episode"])

    def test_spaces(self):
        env = ocean_bench.make(FAMILY)
        a = env.action_space
        self.assertEqual((a.shape, a.dtype), ((6,), np.float32))
        np.testing.assert_array_equal(a.low, -np.ones(6, np.float32))
        np.testing.assert_array_equal(a.high, np.ones(6, np.float32))
        self.assertTrue(np.all(np.isinf(env.observation_space.low)))
        self.assertEqual(env.observation_space.dtype, np.float32)
        a.seed(1)
        self.assertTrue(a.contains(a.sample()))

    def test_same_seed_same_bytes_and_seed_sequence(self):
        env = ocean_bench.make(FAMILY, **PARAMS)
        acts = actions(40, 6)
        first = rollout(env, 7, acts)
        self.assertEqual(len(first), 31)  # reset + 30 steps, truncated at max_steps
        self.assertTrue(first[-1][3])
        self.assertEqual(rollout(env, 7, acts), first)
        self.assertNotEqual(rollout(env, 8, acts), first)
        # reset() after reset(seed=s) continues with s + 1, as in gymnasium
        env.reset(seed=7)
        again = [env.reset()[0].tobytes()]
        self.assertEqual(again[0], rollout(env, 8, acts)[0])

    def test_info_follows_the_schedule(self):
        env = ocean_bench.make(FAMILY, **PARAMS)
        task = ocean_bench.task_sets(FAMILY, 3, **PARAMS)["test"][1]
        obs, info = env.reset(seed=0, options={"task": task})
        self.assertEqual(env.task, task)
        self.assertEqual(info["stage"], 0)
        for t, a in enumerate(actions(30, 6)):
            obs, r, term, trunc, info = env.step(a)
            stage = sum(s <= t for s in task["switch_steps"])
            self.assertEqual(info["stage"], stage)
            self.assertEqual(list(info["goal"]), task["goals"][stage])
            self.assertEqual(info["episode_step"], t + 1)
            self.assertIsInstance(info["shaped_reward"], float)
            self.assertEqual(obs.dtype, np.float32)
        self.assertEqual(info["stage"], 2)

    def test_check_runs_the_env_checker(self):
        self.assertEqual(ocean_bench.check(FAMILY, tasks=1, **PARAMS), 2)
        self.assertEqual(ocean_bench.check("point-robot-multi-goal", tasks=2,
                                           switch_times="per-episode", jitter=3), 4)
        with self.assertRaisesRegex(ValueError, "stagez"):
            ocean_bench.check(FAMILY, stagez=2)
        with self.assertRaisesRegex(ValueError, "tasks must be a positive"):
            ocean_bench.check(FAMILY, tasks=0)

    def test_switch_times_per_episode_follow_each_reset(self):
        params = dict(PARAMS, switch_times="per-episode", jitter=4)
        env = ocean_bench.make(FAMILY, **params)
        task = ocean_bench.task_sets(FAMILY, 3, **params)["test"][1]
        drawn = []
        for seed in (0, 1, 0):
            obs, info = env.reset(seed=seed, options={"task": task})
            schedule = env.task
            self.assertEqual(schedule["goals"], task["goals"])  # the task set fixes the goals
            for t, a in enumerate(actions(30, 6)):
                obs, r, term, trunc, info = env.step(a)
                stage = sum(s <= t for s in schedule["switch_steps"])
                self.assertEqual(info["stage"], stage)
            drawn.append(schedule["switch_steps"])
        self.assertNotEqual(drawn[0], drawn[1])
        self.assertEqual(drawn[0], drawn[2])  # a seed repeats its schedule

    def test_vector_env_equals_single_envs_with_auto_reset(self):
        n, seed, steps = 4, 11, 75  # two auto-resets of each env
        vec = ocean_bench.make_vec(FAMILY, n, threads=2, **PARAMS)
        sets = ocean_bench.task_sets(FAMILY, 0, **PARAMS)["train"]
        acts = actions(steps * n, 6, seed=3).reshape(steps, n, 6)
        obs, _ = vec.reset(seed=seed)
        got = [[[obs[i].tobytes()]] for i in range(n)]  # env i, episode k, rows
        for t in range(steps):
            obs2, rew, term, trunc, info = vec.step(acts[t])
            self.assertIs(obs2, obs)  # the same array, rewritten in place
            for i in range(n):
                last = info["final_obs"][i] if info["_final_obs"][i] else obs[i]
                got[i][-1].append((last.tobytes(), rew[i].tobytes(), bool(term[i]),
                                   bool(trunc[i]), int(info["stage"][i])))
                if info["_final_obs"][i]:
                    self.assertTrue(term[i] or trunc[i])
                    got[i].append([obs[i].tobytes()])
        single = ocean_bench.make(FAMILY, **PARAMS)
        for i in range(n):
            self.assertEqual(len(got[i]), 3)
            for k, episode in enumerate(got[i]):
                t0 = k * 30
                want = rollout(single, seed + i + n * k, acts[t0:t0 + 30, i], sets[i % len(sets)])
                self.assertEqual(episode, want[:len(episode)], f"env {i}, episode {k}")

    def test_vector_views_share_memory_and_are_read_only(self):
        vec = ocean_bench.make_vec(FAMILY, 3, threads=1)
        obs, _ = vec.reset(seed=0)
        base = obs.__array_interface__["data"][0]
        out = vec.step(np.zeros((3, 6), np.float32))
        self.assertEqual(out[0].__array_interface__["data"][0], base)
        self.assertEqual(out[1].shape, (3,))
        self.assertEqual(out[2].dtype, np.bool_)
        with self.assertRaises(ValueError):
            obs[0, 0] = 1.0

    def test_vector_tasks_option(self):
        vec = ocean_bench.make_vec(FAMILY, 2, threads=1, **PARAMS)
        tasks = ocean_bench.task_sets(FAMILY, 5, **PARAMS)["test"][:2]
        vec.reset(seed=0, options={"tasks": tasks})
        _, _, _, _, info = vec.step(np.zeros((2, 6), np.float32))
        np.testing.assert_array_equal(info["goal"], [t["goals"][0] for t in tasks])


class ErrorTest(unittest.TestCase):
    def setUp(self):
        self.env = ocean_bench.make(FAMILY, **PARAMS)
        self.env.reset(seed=0)

    def test_wrong_dtype(self):
        with self.assertRaisesRegex(TypeError, "action: expected a float32 numpy array of shape "
                                    r"\(6,\), got dtype float64"):
            self.env.step(np.zeros(6))

    def test_wrong_shape(self):
        with self.assertRaisesRegex(ValueError, r"action: expected shape \(6,\), got \(5,\)"):
            self.env.step(np.zeros(5, np.float32))
        with self.assertRaisesRegex(ValueError, "C-contiguous"):
            self.env.step(np.zeros(12, np.float32)[::2])

    def test_nan_action_changes_nothing(self):
        acts = actions(30, 6)
        want = rollout(self.env, 4, acts)
        self.env.reset(seed=4)
        bad = acts[0].copy()
        bad[2] = np.nan
        with self.assertRaisesRegex(ValueError, r"action: element 2 is not finite \(nan\)"):
            self.env.step(bad)
        got = [want[0]]
        for a in acts:
            obs, r, term, trunc, info = self.env.step(a)
            got.append((obs.tobytes(), np.float32(r).tobytes(), term, trunc, info["stage"]))
            if term or trunc:
                break
        self.assertEqual(got, want)

    def test_unknown_family_and_parameter(self):
        with self.assertRaisesRegex(ValueError, "cheetah-multi-velocity"):
            ocean_bench.make("cheetah-multi-velocity")
        with self.assertRaisesRegex(ValueError, "stagez"):
            ocean_bench.make(FAMILY, stagez=2)
        with self.assertRaisesRegex(ValueError, "stages"):
            ocean_bench.make(FAMILY, stages=0)
        with self.assertRaisesRegex(ValueError, "stagez"):
            ocean_bench.task_sets(FAMILY, 0, stagez=2)
        with self.assertRaisesRegex(TypeError, "JSON"):
            ocean_bench.make(FAMILY, stages=object())

    def test_step_after_the_episode_ended(self):
        for a in actions(30, 6):
            self.env.step(a)
        with self.assertRaises(RuntimeError):
            self.env.step(np.zeros(6, np.float32))

    def test_bad_options_and_tasks(self):
        with self.assertRaisesRegex(ValueError, "unknown reset option 'tsak'"):
            self.env.reset(options={"tsak": {}})
        other = ocean_bench.task_sets("cheetah-vel", 0)["test"][0]
        with self.assertRaisesRegex(ValueError, "task of family 'cheetah-vel' given to a "
                                    "'cheetah-multi-vel' env"):
            self.env.reset(options={"task": other})
        default = ocean_bench.task_sets(FAMILY, 0)["test"][0]
        with self.assertRaisesRegex(ValueError, r"differ from the env's .* in jitter, max_steps"
                                    r"; make the env with the task's parameters: "
                                    r"make\(task\['family'\], \*\*task\['params'\]\)"):
            self.env.reset(options={"task": default})
        # A task of a set drawn with other counts runs: the counts do not change the env.
        counts = dict(PARAMS, train_tasks=3, test_tasks=2)
        small = ocean_bench.task_sets(FAMILY, 0, **counts)["test"][1]
        obs, info = self.env.reset(seed=0, options={"task": small})
        self.assertEqual(self.env.task["goals"], small["goals"])
        with self.assertRaisesRegex(ValueError, "task: not JSON"):
            self.env.reset(options={"task": "{"})
        with self.assertRaisesRegex(ValueError, "seed must be in"):
            self.env.reset(seed=-1)

    def test_vector_errors_change_nothing(self):
        vec = ocean_bench.make_vec(FAMILY, 2, threads=2, **PARAMS)
        ref = ocean_bench.make_vec(FAMILY, 2, threads=2, **PARAMS)
        vec.reset(seed=1)
        ref.reset(seed=1)
        with self.assertRaisesRegex(ValueError, r"actions: expected shape \(2, 6\), got \(6,\)"):
            vec.step(np.zeros(6, np.float32))
        bad = np.zeros((2, 6), np.float32)
        bad[1, 3] = np.inf
        with self.assertRaisesRegex(ValueError, "actions: element 9 is not finite"):
            vec.step(bad)
        a = actions(2, 6)
        self.assertEqual(vec.step(a)[0].tobytes(), ref.step(a)[0].tobytes())
        with self.assertRaisesRegex(ValueError, "num_envs must be >= 1"):
            ocean_bench.make_vec(FAMILY, 0)
        # Absurd counts are refused naming the argument (threads=1000 aborted the interpreter,
        # 10**9 envs raised bad_alloc), and so are values that are not integers.
        with self.assertRaisesRegex(ValueError, r"threads must be >= 1 and <= 64 .*, got 1000$"):
            ocean_bench.make_vec(FAMILY, 4, threads=1000)
        with self.assertRaisesRegex(ValueError, r"num_envs must be >= 1 and <= 65536, got 10+$"):
            ocean_bench.make_vec(FAMILY, 10**9)
        with self.assertRaisesRegex(ValueError, "threads must be <= 64, got 1000"):
            ocean_bench._core.BatchEnv(FAMILY, 4, 1000, "{}")
        with self.assertRaisesRegex(ValueError, "num_envs must be <= 65536, got 1000000"):
            ocean_bench._core.BatchEnv(FAMILY, 10**6, 1, "{}")
        with self.assertRaisesRegex(TypeError, "num_envs must be an integer, got 'x'"):
            ocean_bench.make_vec(FAMILY, "x")
        with self.assertRaisesRegex(TypeError, "threads must be an integer, got 2.5"):
            ocean_bench.make_vec(FAMILY, 2, threads=2.5)
        with self.assertRaisesRegex(TypeError, "seed must be an integer, got 'x'"):
            ocean_bench.task_sets(FAMILY, seed="x")
        with self.assertRaisesRegex(ValueError, "seed must be in"):
            ocean_bench.task_sets(FAMILY, seed=-1)
        with self.assertRaisesRegex(ValueError, "2 tasks for 3 envs"):
            ocean_bench.make_vec(FAMILY, 3, threads=1).reset(
                options={"tasks": ocean_bench.task_sets(FAMILY, 0)["test"][:2]})


if __name__ == "__main__":
    unittest.main()
