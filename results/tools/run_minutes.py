#!/usr/bin/env python3
"""Minutes per run of each group of an `ocean sweep` folder, from its runs' timing.csv (the sum of
collection, training and evaluation seconds over the iterations; wall clock of this machine,
with whatever else ran beside it). A run that has not reached its num_iterations is left out of
its group's minutes and counted in the last column. With --committed, a run whose timing.csv git
does not track (a run in flight in this working tree) is left out altogether, so that the table
made in a working tree with runs in flight is the one a clean clone makes.
Usage: run_minutes.py [--committed] SWEEP_DIR..."""
import csv, json, os, statistics, subprocess, sys

args = sys.argv[1:]
committed = None
if args and args[0] == "--committed":
    args = args[1:]
    out = subprocess.run(["git", "ls-files", "-z", "--full-name", "--", *args],
                         capture_output=True, check=True).stdout
    top = subprocess.run(["git", "rev-parse", "--show-toplevel"], capture_output=True,
                         check=True, text=True).stdout.strip()
    committed = {os.path.realpath(os.path.join(top, f)) for f in out.decode().split("\0") if f}

print("| sweep | group | runs | minutes per run (mean) | min | max | unfinished |")
print("|---|---|---|---|---|---|---|")
total = 0.0
for sweep in args:
    groups, unfinished = {}, {}
    for run in json.load(open(os.path.join(sweep, "sweep.json")))["runs"]:
        path = os.path.join(sweep, "runs", run["name"], "timing.csv")
        if not os.path.exists(path):
            continue
        if committed is not None and os.path.realpath(path) not in committed:
            continue
        rows = list(csv.DictReader(open(path)))
        name = ", ".join(v for k, v in run["labels"].items() if k != "seed")
        if not rows or int(rows[-1]["iteration"]) < run["config"]["num_iterations"]:
            unfinished[name] = unfinished.get(name, 0) + 1
            continue
        s = sum(float(r["sample_seconds"]) + float(r["train_seconds"]) + float(r["eval_seconds"])
                for r in rows)
        groups.setdefault(name, []).append(s / 60)
    for name in unfinished:
        groups.setdefault(name, [])
    for name, m in groups.items():
        total += sum(m)
        where = os.path.dirname(sweep.rstrip('/'))
        if not m:
            print(f"| {where} | {name} | 0 | - | - | - | {unfinished[name]} |")
            continue
        print(f"| {where} | {name} | {len(m)} | {statistics.fmean(m):.1f} | "
              f"{min(m):.1f} | {max(m):.1f} | {unfinished.get(name, 0)} |")
print(f"\nTotal: {total:.0f} core-minutes ({total / 60:.1f} core-hours) in these runs.")
