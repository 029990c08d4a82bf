"""Runs python/examples/ as a user would: the random rollout, and the vector-env training loop,
which must improve its policy's return on the point robot (from about -20 to better than -10);
and the speed script with a few steps (its figures mean nothing at that size)."""

import os
import re
import subprocess
import sys
import unittest

PYTHON_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")


def example(name, *args):
    r = subprocess.run([sys.executable, os.path.join(PYTHON_DIR, name), *args],
                       capture_output=True, text=True)
    if r.returncode != 0:
        raise AssertionError(f"{name} failed:\n{r.stderr}")
    return r.stdout


class ExamplesTest(unittest.TestCase):
    def test_random_rollout(self):
        out = example("examples/random_rollout.py", "--seed", "1")
        self.assertRegex(out, r"step +1: stage 0, goal \[")
        self.assertRegex(out, r"stage 2, goal")
        self.assertRegex(out, r"500 steps, return -?\d+\.\d{3}")

    def test_train_vec_learns(self):
        out = example("examples/train_vec.py", "--iterations", "15", "--envs", "32")
        m = re.search(r"mean policy return: (\S+) before training, (\S+) after", out)
        before, after = float(m.group(1)), float(m.group(2))
        self.assertLess(before, -15, out)
        self.assertGreater(after, -10, out)

    def test_speed_script_runs(self):
        out = example("benchmarks/speed.py", "--steps", "320", "--repeats", "1")
        self.assertRegex(out, r"single env: median Python/C\+\+ \d+\.\d{3} \(floor 0.5\)")
        self.assertRegex(out, r"vector env of 16, 2 threads: median Python/C\+\+ \d+\.\d{3} "
                         r"\(floor 0.9\)")


if __name__ == "__main__":
    unittest.main()
