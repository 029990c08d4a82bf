#!/usr/bin/env python3
"""Markdown table of test_return per latent family: final iteration and mean of the last 10
iterations, mean +- std over seeds and per seed. Usage: table.py RUNS_DIR [FAMILY ...]"""
import csv, glob, os, re, statistics, sys

runs = sys.argv[1]
order = sys.argv[2:] or ["gaussian", "categorical", "dirichlet", "pearl", "stochastic-pearl", "ocean"]
by = {}
for p in sorted(glob.glob(os.path.join(runs, "*.csv"))):
    m = re.match(r"(.+)-s(\d+)\.csv$", os.path.basename(p))
    if not m: continue
    rows = list(csv.DictReader(open(p)))
    if not rows: continue
    ret = [float(r["test_return"]) for r in rows]
    by.setdefault(m.group(1), []).append((int(m.group(2)), ret[-1], statistics.fmean(ret[-10:]),
                                          max(ret), int(float(rows[-1]["env_steps"])), len(rows)))

def ms(xs):
    return f"{statistics.fmean(xs):.3f} ± {statistics.stdev(xs):.3f}" if len(xs) > 1 else f"{xs[0]:.3f}"

print("| latent / agent | seeds | iterations | env steps | final test_return (mean ± std) | last-10-iteration mean (mean ± std) | per seed: final / last-10 mean / best |")
print("|---|---|---|---|---|---|---|")
for k in [k for k in order if k in by] + [k for k in by if k not in order]:
    v = sorted(by[k])
    per = "; ".join(f"s{s}: {f:.3f} / {l:.3f} / {b:.3f}" for s, f, l, b, _, _ in v)
    print(f"| {k} | {len(v)} | {v[0][5]} | {v[0][4]} | {ms([x[1] for x in v])} | {ms([x[2] for x in v])} | {per} |")
