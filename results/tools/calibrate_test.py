#!/usr/bin/env python3
"""calibrate.py on made-up curves: the budget is the smallest N that passes both conditions, the
larger candidates are counted, and no passing N exits 1 with `no budget passes`."""
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))


def write(path, returns):
    with open(path, "w") as f:
        f.write("iteration,test_return,qf_loss\n")
        for it in range(1, max(returns) + 1):
            f.write(f"{it},{returns.get(it, '')},1.0\n")


def calibrate(oracle, still, *extra):
    with tempfile.TemporaryDirectory() as d:
        write(os.path.join(d, "o.csv"), oracle)
        write(os.path.join(d, "s.csv"), still)
        out = subprocess.run([sys.executable, os.path.join(HERE, "calibrate.py"),
                              os.path.join(d, "o.csv"), os.path.join(d, "s.csv"), "400", *extra],
                             capture_output=True, text=True)
    return out.returncode, out.stdout.splitlines()


def check(cond, what):
    if not cond:
        sys.exit(f"calibrate_test: {what}")


still = {5: -101.0, 10: -99.0}  # mean -100: a clear gain at 4N is >= 10 by default
# Closed at N (R(4N) - S): 5 -> 29% (70), 10 -> 60% (100, pass), 15 -> 40% (100), 20 -> 70% (100).
oracle = {5: -80.0, 10: -40.0, 15: -60.0, 20: -30.0, 40: 0.0, 60: 0.0, 80: 0.0}
code, lines = calibrate(oracle, still)
check(code == 0, f"exit {code} where N = 10 passes")
check(lines[0].startswith("standing still -100.0 (mean of 2 evaluations"), lines[0])
check("a clear gain at 4N is >= 10.0" in lines[0], lines[0])
check([l.split()[-1] for l in lines[1:5]] == ["fail", "pass", "fail", "pass"], lines[1:5])
check("closed   60%" in lines[2], lines[2])
check(lines[-2:] == ["budget 10", "larger candidates: 1 of 2 pass"], lines[-2:])

# A MIN_GAIN above every 4x gain: nothing passes.
code, lines = calibrate(oracle, still, "150")
check(code == 1 and lines[-1] == "no budget passes", (code, lines[-1]))
print("calibrate_test: ok")
