#!/usr/bin/env python3
"""Reference return of a cheetah that stands still (vx = 0, no control cost) on each seed's test tasks:
-sum_t |v*(t)| over an episode, the active goal at step t being the number of switch steps <= t.
Usage: standstill.py TASKS.json [...]   (prints the mean over test tasks per file)"""
import bisect, json, statistics as st, sys

for path in sys.argv[1:]:
    d = json.load(open(path))
    rets = []
    for task in d["test"]:
        steps = int(task["params"]["max_steps"])
        goals, sw = [g[0] for g in task["goals"]], sorted(task["switch_steps"])
        rets.append(-sum(abs(goals[bisect.bisect_right(sw, t)]) for t in range(steps)))
    print(f"{path}: stand-still return, mean over {len(rets)} test tasks = {st.fmean(rets):.3f}")
