#!/usr/bin/env python3
"""Minutes per run of each group of an `ocean sweep` folder, from its runs' timing.csv (the sum of
collection, training and evaluation seconds over the iterations; wall clock of this machine,
with whatever else ran beside it). Usage: run_minutes.py SWEEP_DIR..."""
import csv, json, os, statistics, sys

print("| sweep | group | runs | minutes per run (mean) | min | max |")
print("|---|---|---|---|---|---|")
total = 0.0
for sweep in sys.argv[1:]:
    groups = {}
    for run in json.load(open(os.path.join(sweep, "sweep.json")))["runs"]:
        path = os.path.join(sweep, "runs", run["name"], "timing.csv")
        if not os.path.exists(path):
            continue
        rows = list(csv.DictReader(open(path)))
        s = sum(float(r["sample_seconds"]) + float(r["train_seconds"]) + float(r["eval_seconds"])
                for r in rows)
        name = ", ".join(v for k, v in run["labels"].items() if k != "seed")
        groups.setdefault(name, []).append(s / 60)
    for name, m in groups.items():
        total += sum(m)
        print(f"| {os.path.dirname(sweep.rstrip('/'))} | {name} | {len(m)} | {statistics.fmean(m):.1f} | "
              f"{min(m):.1f} | {max(m):.1f} |")
print(f"\nTotal: {total:.0f} core-minutes ({total / 60:.1f} core-hours) in these runs.")
