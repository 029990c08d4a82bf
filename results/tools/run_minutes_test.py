#!/usr/bin/env python3
"""run_minutes.py on a made-up sweep in a throwaway git repository: a finished run's minutes are its
seconds summed, a run short of num_iterations is counted as unfinished, and --committed leaves out
the runs whose timing.csv git does not track (runs in flight in a working tree)."""
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))


def check(cond, what):
    if not cond:
        sys.exit(f"run_minutes_test: {what}")


def run(name, seconds):
    d = os.path.join("sweep", "runs", name)
    os.makedirs(d)
    with open(os.path.join(d, "timing.csv"), "w") as f:
        f.write("iteration,sample_seconds,train_seconds,eval_seconds\n")
        for it, s in enumerate(seconds, 1):
            f.write(f"{it},{s / 2},{s / 4},{s / 4}\n")


def minutes(*args):
    out = subprocess.run([sys.executable, os.path.join(HERE, "run_minutes.py"), *args, "sweep"],
                         capture_output=True, text=True, check=True)
    return [l for l in out.stdout.splitlines()[2:] if l.startswith("|")]


with tempfile.TemporaryDirectory() as d:
    os.chdir(d)
    runs = [("seed-0_agent-a", "a"), ("seed-1_agent-a", "a"), ("seed-0_agent-b", "b")]
    os.makedirs("sweep")
    with open("sweep/sweep.json", "w") as f:
        json.dump({"runs": [{"name": n, "labels": {"seed": n[5], "agent": a},
                             "config": {"num_iterations": 2}} for n, a in runs]}, f)
    run("seed-0_agent-a", [60, 120])  # 3 minutes, committed
    git = ["git", "-c", "user.name=t", "-c", "user.email=t@t"]
    subprocess.run(git + ["init", "-q"], check=True)
    subprocess.run(git + ["add", "."], check=True)
    subprocess.run(git + ["commit", "-q", "-m", "one run"], check=True)
    run("seed-1_agent-a", [300, 300])  # 10 minutes, finished but not committed
    run("seed-0_agent-b", [60])  # in flight: 1 of 2 iterations, not committed
    rows = minutes()
    check(rows == ["|  | a | 2 | 6.5 | 3.0 | 10.0 | 0 |", "|  | b | 0 | - | - | - | 1 |"], rows)
    rows = minutes("--committed")
    check(rows == ["|  | a | 1 | 3.0 | 3.0 | 3.0 | 0 |"], rows)
    os.chdir(HERE)
print("run_minutes_test: ok")
