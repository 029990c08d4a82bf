#!/usr/bin/env python3
"""goal_tracking.py on made-up trajectories with known answers: a policy at each stage's goal has
slope 1, correlation 1 and no error; one that stands still has slope 0 and error the mean |goal|;
one at half the goal plus 1 has slope 0.5; the first SETTLE steps of a stage do not count."""
import csv
import json
import math
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from goal_tracking import tracking  # noqa: E402


def check(cond, what):
    if not cond:
        sys.exit(f"goal_tracking_test: {what}")


goals = [[[2.0], [-1.0], [0.5]], [[1.0], [3.0], [0.0]]]
with tempfile.TemporaryDirectory() as d:
    tasks = os.path.join(d, "tasks.json")
    json.dump({"train": [], "test": [{"goals": g, "switch_steps": [10, 20]} for g in goals]},
              open(tasks, "w"))
    traj = os.path.join(d, "t.csv")
    with open(traj, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["task", "run", "trajectory", "step", "stage", "obs_0", "obs_1", "reward"])
        for task, g in enumerate(goals):
            for step in range(30):
                stage = step // 10
                first = step % 10 < 3  # the settling steps: far off, and they must not count
                goal = g[stage][0]
                w.writerow([task, 0, 0, step, stage, 0.0, 99.0 if first else goal, 0])
                w.writerow([task, 0, 1, step, stage, 0.0, -99.0 if first else 0.0, 0])
                w.writerow([task, 0, 2, step, stage, 0.0, 0.5 * goal + 1, 0])
    t = tracking(traj, tasks, vel=1, settle=3)
    n, slope, corr, err, _ = t[0]
    check(n == 6 and math.isclose(slope, 1) and math.isclose(corr, 1) and err < 1e-12,
          f"at the goal: {t[0]}")
    n, slope, corr, err, mean_v = t[1]
    mean_abs_goal = sum(abs(x[0]) for g in goals for x in g) / 6
    check(slope == 0 and corr == 0 and math.isclose(err, mean_abs_goal) and mean_v == 0,
          f"standing still: {t[1]}")
    check(math.isclose(t[2][1], 0.5) and math.isclose(t[2][2], 1), f"half the goal plus 1: {t[2]}")
print("goal_tracking_test: ok")
