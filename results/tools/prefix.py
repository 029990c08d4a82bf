#!/usr/bin/env python3
"""The first N iterations of a run as a run folder of N iterations: DST/config.json is SRC's with
num_iterations = N, DST/metrics.csv SRC's rows up to iteration N. A run is deterministic for its
seed and nothing in it depends on num_iterations, so this is the run of N iterations.

    prefix.py SRC_RUN DST_RUN N"""
import csv
import json
import os
import sys

src, dst, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
os.makedirs(dst, exist_ok=True)
config = json.load(open(src + "/config.json"))
config["num_iterations"] = n
json.dump(config, open(dst + "/config.json", "w"), indent=2)
rows = list(csv.DictReader(open(src + "/metrics.csv")))
with open(dst + "/metrics.csv", "w") as out:
    w = csv.DictWriter(out, rows[0].keys(), lineterminator="\n")
    w.writeheader()
    w.writerows(r for r in rows if int(float(r["iteration"])) <= n)
