#!/usr/bin/env python3
"""Diagnostics over the last 20 iterations, averaged over seeds: test return by eval trajectory
index, train_return, kl; plus the whole-run mean of test_return and a NaN check. n/a: the column is absent
(train_return is only written when num_eval_train_tasks > 0).
Usage: diag.py SWEEP_DIR   (an `ocean sweep` folder; groups its runs by every axis but seed)"""
import csv, json, math, os, statistics as st, sys

sweep = sys.argv[1]
groups = {}
for run in json.load(open(os.path.join(sweep, "sweep.json")))["runs"]:
    name = ", ".join(v for k, v in run["labels"].items() if k != "seed")
    groups.setdefault(name, []).append(os.path.join(sweep, "runs", run["name"], "metrics.csv"))
print("| group | seeds | traj0 | traj1 | traj2 | train_return | kl | whole-run mean test_return | NaN/inf in metrics |")
print("|---|---|---|---|---|---|---|---|---|")
for n, paths in groups.items():
    per, bad = [], False
    for p in paths:
        r = list(csv.DictReader(open(p)))
        last = r[-20:]
        g = lambda k: st.fmean(float(x[k]) for x in last) if k in last[0] else float("nan")
        per.append([g("test_return_traj0"), g("test_return_traj1"), g("test_return_traj2"),
                    g("train_return"), g("kl"), st.fmean(float(x["test_return"]) for x in r)])
        bad |= any(not math.isfinite(float(v)) for x in r for v in x.values() if v not in ("", None))
    if not per: continue
    m = [st.fmean(o[i] for o in per) for i in range(6)]
    print(f"| {n} | {len(per)} | " + " | ".join("n/a" if math.isnan(v) else f"{v:.3f}" for v in m) + f" | {'yes' if bad else 'no'} |")
