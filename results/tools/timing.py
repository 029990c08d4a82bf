#!/usr/bin/env python3
"""Minutes a run of N iterations takes, from a short run's timing.csv (same keys but
num_iterations), on the machine that made it.

    timing.py TIMING.csv N EVAL_EVERY

Iteration 1 also collects every train task's initial steps, so it counts once as measured; the
later iterations' mean collection + training time counts N - 1 times, and the mean time of an
evaluating iteration's evaluation N / EVAL_EVERY times."""
import csv
import statistics
import sys

rows = list(csv.DictReader(open(sys.argv[1])))
n, every = int(sys.argv[2]), int(sys.argv[3])
if len(rows) < 2:
    sys.exit(f"{sys.argv[1]}: need at least 2 iterations, found {len(rows)}")
work = [float(r["sample_seconds"]) + float(r["train_seconds"]) for r in rows]
evals = [float(r["eval_seconds"]) for r in rows if int(float(r["iteration"])) % every == 0]
per_iter = statistics.fmean(work[1:])
per_eval = statistics.fmean(evals) if evals else 0.0
total = work[0] + (n - 1) * per_iter + n // every * per_eval
print(f"{sys.argv[1]}: {len(rows)} iterations measured, {per_iter:.2f} s per iteration "
      f"(+ {per_eval:.2f} s per evaluation, first iteration {work[0]:.2f} s): "
      f"{total / 60:.1f} minutes for {n} iterations")
