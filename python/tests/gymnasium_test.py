"""Tests of ocean_bench with gymnasium importable: Env is a gymnasium.Env with gymnasium's Box
spaces, VectorEnv a gymnasium.vector.VectorEnv in same-step auto-reset mode, and every family is
registered (gymnasium.make("ocean/cheetah-multi-vel-v0") gives the same trajectory as
ocean_bench.make). Uses the real gymnasium when it is installed; otherwise (Debian 12 has no
package) the stand-in in python/tests/standin/, which says so on stderr."""

import os
import sys
import unittest

try:
    import gymnasium
except ImportError:
    sys.path.insert(0, os.path.join(os.path.dirname(__file__), "standin"))
    import gymnasium
    print("gymnasium_test: gymnasium is not installed; testing against python/tests/standin/, "
          "a stand-in, not gymnasium", file=sys.stderr)

import numpy as np  # noqa: E402

import ocean_bench  # noqa: E402


class GymnasiumTest(unittest.TestCase):
    def test_env_is_a_gymnasium_env_with_gymnasium_spaces(self):
        env = ocean_bench.make("cheetah-multi-vel")
        self.assertIs(ocean_bench.gymnasium, gymnasium)
        self.assertIsInstance(env, gymnasium.Env)
        self.assertIsInstance(env.action_space, gymnasium.spaces.Box)
        self.assertEqual(env.action_space.shape, (6,))
        self.assertEqual(env.observation_space.dtype, np.float32)
        env.reset(seed=3)
        self.assertIsNotNone(env.np_random)  # gymnasium.Env.reset(seed) ran

    def test_every_family_is_registered(self):
        for f in ocean_bench.families():
            self.assertIn(f"ocean/{f['name']}-v0", gymnasium.registry)

    def test_gymnasium_make_equals_ocean_bench_make(self):
        params = {"max_steps": 25, "stages": 2, "jitter": 2}
        a = gymnasium.make("ocean/cheetah-multi-vel-v0", **params)
        b = ocean_bench.make("cheetah-multi-vel", **params)
        acts = np.random.default_rng(0).uniform(-1, 1, (25, 6)).astype(np.float32)
        for env in (a, b):
            obs, info = env.reset(seed=9)
            rows = [obs.tobytes()]
            for act in acts:
                obs, r, term, trunc, info = env.step(act)
                rows.append((obs.tobytes(), r, term, trunc, info["stage"]))
            env.rows = rows
        self.assertEqual(a.rows, b.rows)
        self.assertTrue(a.rows[-1][3])  # truncated at max_steps

    def test_make_vec(self):
        vec = gymnasium.make_vec("ocean/point-robot-v0", num_envs=3)
        self.assertIsInstance(vec, gymnasium.vector.VectorEnv)
        self.assertEqual(vec.metadata["autoreset_mode"], gymnasium.vector.AutoresetMode.SAME_STEP)
        obs, _ = vec.reset(seed=0)
        self.assertEqual(obs.shape, (3, 2))
        self.assertEqual(vec.single_action_space.shape, (2,))


if __name__ == "__main__":
    unittest.main()
