"""Runs python/examples/ as a user would: the random rollout, and the vector-env training loop,
which must improve its policy's return on the point robot (from about -20 to better than -10)."""

import os
import re
import subprocess
import sys
import unittest

EXAMPLES = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "examples")


def example(name, *args):
    r = subprocess.run([sys.executable, os.path.join(EXAMPLES, name), *args],
                       capture_output=True, text=True)
    if r.returncode != 0:
        raise AssertionError(f"{name} failed:\n{r.stderr}")
    return r.stdout


class ExamplesTest(unittest.TestCase):
    def test_random_rollout(self):
        out = example("random_rollout.py", "--seed", "1")
        self.assertRegex(out, r"step +1: stage 0, goal \[")
        self.assertRegex(out, r"stage 2, goal")
        self.assertRegex(out, r"500 steps, return -?\d+\.\d{3}")

    def test_train_vec_learns(self):
        out = example("train_vec.py", "--iterations", "15", "--envs", "32")
        m = re.search(r"mean policy return: (\S+) before training, (\S+) after", out)
        before, after = float(m.group(1)), float(m.group(2))
        self.assertLess(before, -15, out)
        self.assertGreater(after, -10, out)


if __name__ == "__main__":
    unittest.main()
