"""Tests against the `ocean` program (OCEAN_BINARY): task_sets equals a run's tasks.json; the
Python env, given the seeds and actions of `ocean eval --trajectories`, reproduces the C++ env's
trajectory byte for byte; load_agent replays `ocean eval` (examples/replay_eval.py) with the same
returns and every step identical; bad checkpoints raise. Three tiny runs: PEARL on a 3-stage
cheetah, OCEAN (with its local encoder) on the two-goal point robot, RL2 on the point robot."""

import csv
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import numpy as np

import ocean_bench

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "examples"))
from replay_eval import replay_eval  # noqa: E402

OCEAN = os.environ["OCEAN_BINARY"]
TINY = {"latent": [{"family": "gaussian", "groups": 1, "dim": 2}], "net_size": 16, "net_depth": 1,
        "encoder_size": 16, "encoder_depth": 1, "num_iterations": 2, "num_tasks_sample": 2,
        "num_train_steps_per_itr": 3, "meta_batch": 2, "batch_size": 16,
        "embedding_batch_size": 8, "num_eval_train_tasks": 0, "num_evals": 2, "threads": 1}
RUNS = {
    "pearl": {"agent": "pearl", "task": "cheetah-multi-vel", "seed": 3,
              "task_params": {"train_tasks": 3, "test_tasks": 2, "max_steps": 40, "jitter": 2},
              "num_initial_steps": 80, "num_steps_prior": 40, "num_extra_rl_steps_posterior": 40,
              "num_steps_per_eval": 80, "max_path_length": 40},
    "ocean": {"agent": "ocean", "task": "point-robot-multi-goal", "seed": 5,
              "task_params": {"train_tasks": 3, "test_tasks": 2},
              "local_latent": [{"family": "categorical", "groups": 1, "dim": 3}],
              "temporal_resolution": 5, "num_initial_steps": 80, "num_steps_prior": 40,
              "num_extra_rl_steps_posterior": 40, "num_steps_per_eval": 120},
    "rl2": {"agent": "rl2", "task": "point-robot", "seed": 7,
            "task_params": {"train_tasks": 3, "test_tasks": 2}, "rl2_hidden": 8, "rl2_trials": 2,
            "rl2_epochs": 1, "episodes_per_trial": 2, "num_steps_per_eval": 60},
}


def run(*args):
    r = subprocess.run([OCEAN, *args], capture_output=True, text=True)
    if r.returncode != 0:
        raise AssertionError(f"ocean {' '.join(args)} failed:\n{r.stderr}")
    return r.stdout


def eval_table(stdout, returns):
    """The returns `ocean eval` printed, as text, in the shape of `returns`."""
    lines = stdout.splitlines()
    start = next(i for i, l in enumerate(lines) if l.startswith("task ")) + 1
    return [lines[start + i].split()[-len(r):] for i, r in enumerate(returns)]


def read_steps(path):
    """The rows of `ocean eval --trajectories`: per trajectory (in order), its stages, obs,
    actions (float32) and rewards (float32)."""
    trajs = {}
    with open(path) as f:
        for row in csv.DictReader(f):
            key = (int(row["task"]), int(row["run"]), int(row["trajectory"]))
            t = trajs.setdefault(key, {"stage": [], "obs": [], "action": [], "reward": []})
            t["stage"].append(int(row["stage"]))
            t["obs"].append([float(row[k]) for k in row if k.startswith("obs_")])
            t["action"].append([float(row[k]) for k in row if k.startswith("action_")])
            t["reward"].append(float(row["reward"]))
    for t in trajs.values():
        for k in ("obs", "action", "reward"):
            t[k] = np.array(t[k], np.float32)
    return trajs


class AgentTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="ocean_python_agent_test_")
        cls.runs = {}
        for name, spec in RUNS.items():
            run_dir = os.path.join(cls.tmp, name)
            config = os.path.join(cls.tmp, name + ".json")
            with open(config, "w") as f:
                json.dump({**TINY, **spec, "run_dir": run_dir}, f)
            run("train", config)
            steps = os.path.join(cls.tmp, name + "_steps.csv")
            cls.runs[name] = (run_dir, run("eval", run_dir, "--trajectories", steps),
                              read_steps(steps))

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def test_task_sets_equal_tasks_json(self):
        for name, (run_dir, _, _) in self.runs.items():
            with open(os.path.join(run_dir, "tasks.json")) as f:
                want = json.load(f)
            spec = RUNS[name]
            self.assertEqual(ocean_bench.task_sets(spec["task"], spec["seed"],
                                                   **spec["task_params"]), want)
            self.assertNotEqual(ocean_bench.task_sets(spec["task"], spec["seed"] + 1,
                                                      **spec["task_params"]), want)

    def test_env_reproduces_the_cpp_trajectory(self):
        for name, (run_dir, _, trajs) in self.runs.items():
            agent = ocean_bench.load_agent(run_dir)  # only for the env seeds ocean eval used
            env = agent.make_env()
            task_run = None
            for (k, run_, _), t in trajs.items():  # in the order ocean eval ran them
                options = None
                if (k, run_) != task_run:  # each run starts the task's schedule afresh
                    task_run, options = (k, run_), {"task": agent.task_sets["test"][k]}
                obs, _ = env.reset(seed=agent.next_env_seed(), options=options)
                for s, action in enumerate(t["action"]):
                    self.assertEqual(obs.tobytes(), t["obs"][s].tobytes(), f"{name} {k} step {s}")
                    obs, reward, _, _, info = env.step(action)
                    self.assertEqual(np.float32(reward), t["reward"][s])
                    self.assertEqual(info["stage"], t["stage"][s])

    def test_load_agent_replays_ocean_eval(self):
        for name, (run_dir, stdout, trajs) in self.runs.items():
            agent = ocean_bench.load_agent(os.path.join(run_dir, "checkpoint.bin"))
            self.assertEqual(agent.iteration, TINY["num_iterations"])
            steps = {}

            def on_step(task, run_, traj, t, stage, obs, action, reward):
                s = steps.setdefault((task, run_, traj),
                                     {"stage": [], "obs": [], "action": [], "reward": []})
                s["stage"].append(stage)
                s["obs"].append(obs)
                s["action"].append(action)
                s["reward"].append(reward)

            returns = replay_eval(agent, on_step)
            self.assertEqual([[f"{r:.3f}" for r in rets] for rets in returns],
                             eval_table(stdout, returns), name)
            self.assertEqual(list(steps), list(trajs))
            for key, s in steps.items():
                self.assertEqual(s["stage"], trajs[key]["stage"])
                for k in ("obs", "action", "reward"):
                    self.assertEqual(np.array(s[k], np.float32).tobytes(),
                                     trajs[key][k].tobytes(), f"{name} {key} {k}")
            # the returns depend on the agent: its stochastic actions differ from the mode
            agent = ocean_bench.load_agent(run_dir)
            obs, _ = agent.make_env().reset(seed=0)
            agent.reset_belief()
            agent.start_trajectory()
            self.assertNotEqual(agent.act(obs, deterministic=False).tobytes(),
                                agent.act(obs, deterministic=True).tobytes())

    def test_bad_input(self):
        run_dir = self.runs["pearl"][0]
        with self.assertRaisesRegex(RuntimeError, "no such checkpoint file or run folder"):
            ocean_bench.load_agent(os.path.join(self.tmp, "missing"))
        broken = os.path.join(self.tmp, "broken")
        shutil.copytree(run_dir, broken)
        ckpt = os.path.join(broken, "checkpoint.bin")
        with open(ckpt, "r+b") as f:
            f.truncate(os.path.getsize(ckpt) // 2)
        with self.assertRaisesRegex(Exception, "checkpoint.bin"):
            ocean_bench.load_agent(broken)
        agent = ocean_bench.load_agent(run_dir)
        agent.reset_belief()
        agent.start_trajectory()
        with self.assertRaisesRegex(ValueError, r"obs: expected shape \(20,\), got \(2,\)"):
            agent.act(np.zeros(2, np.float32))
        with self.assertRaisesRegex(TypeError, "obs: expected a float32"):
            agent.act(np.zeros(20))
        obs, act = np.zeros(20, np.float32), np.zeros(6, np.float32)
        with self.assertRaisesRegex(ValueError, "reward is not finite"):
            agent.observe(obs, act, float("nan"), obs)
        with self.assertRaisesRegex(ValueError, "next_obs: element 0 is not finite"):
            agent.observe(obs, act, 0.0, np.full(20, np.nan, np.float32))


if __name__ == "__main__":
    unittest.main()
