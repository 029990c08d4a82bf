#!/usr/bin/env python3
"""A Markdown table of the keys where a preset differs from another, each with its `extends`
chain applied (run_dir left out): key, BASE's value, PRESET's value.

    preset_diff.py PRESET BASE"""
import json
import os
import sys


def resolve(path):
    """The preset at `path` with its `extends` applied as `ocean` applies it: one file or a
    list applied in order, each with its own chain, then the file's own keys."""
    config = json.load(open(path))
    parents = config.pop("extends", [])
    resolved = {}
    for parent in [parents] if isinstance(parents, str) else parents:
        resolved.update(resolve(os.path.join(os.path.dirname(path), parent)))
    resolved.update(config)
    return resolved


preset, base = resolve(sys.argv[1]), resolve(sys.argv[2])
print(f"| key | `{os.path.basename(sys.argv[2])}` | `{os.path.basename(sys.argv[1])}` |")
print("|---|---|---|")
for k, v in preset.items():
    if k != "run_dir" and base.get(k) != v:
        print(f"| `{k}` | {json.dumps(base.get(k))} | {json.dumps(v)} |")
