#!/usr/bin/env python3
"""Reference returns on each run's test tasks: an oracle that knows the active goal (and when it
switches) and moves straight at it (each coordinate clipped to +-0.1 per step), and a robot that
stands still at the origin. Dense reward -|s' - g|; sparse 1 - d inside the 0.2 goal radius, else
0. The goal active at step t is goals[number of switch steps <= t].
Usage: oracle.py TASKS.json [...]"""
import bisect, json, math, statistics as st, sys

for path in sys.argv[1:]:
    tasks = json.load(open(path))["test"]
    dense, sparse, still = [], [], []
    for task in tasks:
        x, rd, rs, r0 = [0.0, 0.0], 0.0, 0.0, 0.0
        switches = sorted(task["switch_steps"])
        for t in range(int(task["params"].get("max_steps", 20))):
            g = task["goals"][bisect.bisect_right(switches, t)]
            x = [xi + max(-0.1, min(0.1, gi - xi)) for xi, gi in zip(x, g)]
            d = math.dist(x, g)
            rd -= d
            rs += 1 - d if d <= 0.2 else 0.0
            r0 -= math.hypot(*g)
        dense.append(rd)
        sparse.append(rs)
        still.append(r0)
    still = st.fmean(still)
    print(f"{path}: {len(tasks)} test tasks; oracle dense {st.fmean(dense):.3f}, sparse "
          f"{st.fmean(sparse):.3f}; standing still dense {still:.3f}, sparse 0")
