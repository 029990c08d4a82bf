#!/usr/bin/env python3
"""Where the evaluated point robot ends up: per eval trajectory index, the mean distance of the
last position from the origin and from the goal, and the share of trajectories that end within
the 0.2 goal radius. Reads `ocean eval RUN --trajectories FILE.csv` output and the run's tasks.
Usage: endpoints.py TRAJECTORIES.csv TASKS.json"""
import csv, json, math, statistics as st, sys

rows = csv.DictReader(open(sys.argv[1]))
tasks = json.load(open(sys.argv[2]))["test"]
last = {}
for r in rows:  # the position after the last step: obs + 0.1 clip(action)
    x = [float(r[f"obs_{j}"]) + 0.1 * max(-1.0, min(1.0, float(r[f"action_{j}"]))) for j in (0, 1)]
    last[(int(r["task"]), int(r["run"]), int(r["trajectory"]))] = x
by = {}
for (task, _, k), x in last.items():
    g = tasks[task]["goals"][-1]
    by.setdefault(k, []).append((math.hypot(*x), math.dist(x, g)))
print("| trajectory | n | end radius | end distance to goal | within 0.2 of goal |")
print("|---|---|---|---|---|")
for k in sorted(by):
    v = by[k]
    print(f"| {k} | {len(v)} | {st.fmean(a for a, _ in v):.3f} | {st.fmean(d for _, d in v):.3f} "
          f"| {sum(d <= 0.2 for _, d in v) / len(v):.2f} |")
