#!/usr/bin/env python3
"""Does a policy follow the active goal velocity? From `ocean eval CHECKPOINT --trajectories F.csv`
on a velocity task (Cheetah-Multi-Vel, Cheetah-Fwd-Back's sign is not a velocity goal) and the run's
tasks.json: for each evaluation trajectory index (0 = the prior's, 1+ = the posterior's), over every
(test task, run, stage) of that index, the mean forward velocity of the stage's steps after the
first SETTLE (default 25) against the stage's goal velocity: the least-squares slope and the
correlation (1 and 1: it follows each goal; 0: it does the same whatever the goal), the mean
|velocity - goal|, and the mean velocity. The forward velocity is obs column VEL (default 8,
the cheetah's qvel[0]).
Usage: goal_tracking.py TRAJECTORIES.csv TASKS.json [--vel 8] [--settle 25]"""
import csv
import json
import statistics as st
import sys


def tracking(trajectories, tasks, vel=8, settle=25):
    """{trajectory index: (pieces, slope, correlation, mean |v - goal|, mean v)}"""
    goals = [[g[0] for g in t["goals"]] for t in json.load(open(tasks))["test"]]
    steps = {}  # (task, run, trajectory, stage) -> velocities after the first `settle` steps
    seen = {}  # the same key -> steps of the stage so far
    for row in csv.DictReader(open(trajectories)):
        key = (int(row["task"]), int(row["run"]), int(row["trajectory"]), int(row["stage"]))
        seen[key] = seen.get(key, 0) + 1
        if seen[key] > settle:
            steps.setdefault(key, []).append(float(row[f"obs_{vel}"]))
    out = {}
    for index in sorted({k[2] for k in steps}):
        keys = [k for k in steps if k[2] == index]
        v = [st.fmean(steps[k]) for k in keys]
        g = [goals[k[0]][k[3]] for k in keys]
        if len(keys) < 2 or st.pvariance(g) == 0:
            slope = corr = float("nan")
        else:
            slope = st.covariance(g, v) / st.variance(g)
            corr = st.correlation(g, v) if st.pvariance(v) > 0 else 0.0
        err = st.fmean(abs(a - b) for a, b in zip(v, g))
        out[index] = (len(keys), slope, corr, err, st.fmean(v))
    return out


if __name__ == "__main__":
    args = sys.argv[1:]
    opts = {"--vel": 8, "--settle": 25}
    for name in opts:
        if name in args:
            i = args.index(name)
            opts[name] = int(args[i + 1])
            del args[i:i + 2]
    if len(args) != 2:
        sys.exit(__doc__.splitlines()[-1])
    try:
        result = tracking(*args, opts["--vel"], opts["--settle"])
    except (OSError, KeyError, ValueError, IndexError) as e:  # a missing file, column or task
        sys.exit(f"goal_tracking.py: {' '.join(args)}: {type(e).__name__}: {e}")
    print("| trajectory | stages | slope | correlation | mean abs(v - goal) | mean v |")
    print("|---|---|---|---|---|---|")
    for index, (n, slope, corr, err, mean_v) in result.items():
        print(f"| {index} | {n} | {slope:.3f} | {corr:.3f} | {err:.3f} | {mean_v:.3f} |")
