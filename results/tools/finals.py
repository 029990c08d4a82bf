#!/usr/bin/env python3
"""Each run's last evaluation, a line per run: its final test_return, iteration, train steps
and env steps (read from metrics.csv).

    finals.py RUN_DIR..."""
import csv
import sys

for path in sys.argv[1:]:
    r = [x for x in csv.DictReader(open(path + "/metrics.csv")) if x["test_return"]]
    print(path, "final test_return", r[-1]["test_return"], "at iteration", r[-1]["iteration"],
          "train_steps", r[-1]["train_steps"], "env_steps", r[-1]["env_steps"])
