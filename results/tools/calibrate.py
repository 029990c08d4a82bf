#!/usr/bin/env python3
"""The calibration rule of issue 14 on one oracle run that lasts at least four times the budget.

    calibrate.py ORACLE_METRICS.csv STILL_METRICS.csv UPDATES_PER_ITERATION [MIN_GAIN]

A run is deterministic for its seed and nothing in it depends on num_iterations, so the oracle's
return at iteration N of a long run is the final return of a run of N iterations with the same
keys. With S the standing-still return and R(n) the oracle's test return at iteration n, the 1x
budget is the smallest evaluated N with 4N evaluated too such that
    R(4N) - S >= MIN_GAIN              (at 4x the oracle clearly learned; MIN_GAIN, in return
                                        units, defaults to 10% of |S|: give it where S is near 0), and
    R(N) - S >= (R(4N) - S) / 2        (at 1x it closed half of that gap).
Prints one line per candidate N, then `budget N` and how many of the larger candidates pass too
(a pass on one high evaluation, with the larger N failing, is a budget on a noisy curve); exits 1
if none passes."""
import csv
import statistics
import sys


def returns(path):
    rows = list(csv.DictReader(open(path)))
    return {int(float(r["iteration"])): float(r["test_return"]) for r in rows if r["test_return"]}


def main():
    oracle, still, updates = returns(sys.argv[1]), returns(sys.argv[2]), int(sys.argv[3])
    s = statistics.fmean(still.values())  # every evaluation of the same zero-action policy
    min_gain = float(sys.argv[4]) if len(sys.argv) > 4 else 0.1 * abs(s)
    print(f"standing still {s:.1f} (mean of {len(still)} evaluations, "
          f"{min(still.values()):.1f} to {max(still.values()):.1f}); "
          f"a clear gain at 4N is >= {min_gain:.1f}")
    found, passed = None, []
    for n in sorted(k for k in oracle if 4 * k in oracle):
        r1, r4 = oracle[n], oracle[4 * n]
        ok = r4 - s >= min_gain and r1 - s >= (r4 - s) / 2
        print(f"N={n:4d} ({n * updates:6d} updates): R(N) {r1:7.1f}, R(4N) {r4:7.1f}, "
              f"gain at 4N {r4 - s:6.1f}, closed {(r1 - s) / (r4 - s) if r4 != s else 0:5.0%}"
              f"  {'pass' if ok else 'fail'}")
        if ok and found is None:
            found = n
        passed.append(ok)
    if found is None:
        print("no budget passes")
        return 1
    print(f"budget {found}")
    above = passed[sorted(k for k in oracle if 4 * k in oracle).index(found) + 1:]
    print(f"larger candidates: {sum(above)} of {len(above)} pass")
    return 0


if __name__ == "__main__":
    sys.exit(main())
