#!/usr/bin/env python3
"""When each run starts to learn: per run (NAME=RUN_DIR) the first iteration at which

  - the global posterior's KL to its prior (kl_global, else kl) exceeds --kl (default 0.01),
  - the belief spread over test tasks (belief_spread, where logged) exceeds --spread (default
    0.1; the spread is a ratio of traces, so latent numbers left at the prior widen its
    denominator: PEARL's 12-number Gaussian on Cheetah-Fwd-Back runs at 0.1-0.3 once it works),
  - the policy's log_pi rises --log-pi (default 0.18) above its first iteration's value
    (the initial policy's entropy; -4.08 on the cheetah's 6 actions),
  - the test return exceeds --return (default 300),

and the run's final test return; "never" where it does not happen, "-" where the run does not
log the column.

    start_table.py [--kl X] [--spread X] [--log-pi X] [--return X] NAME=RUN_DIR...

Reads metrics.csv only (never writes into a run) and prints a Markdown table."""
import csv
import sys


def rows(run):
    try:
        with open(f"{run}/metrics.csv") as f:
            return list(csv.DictReader(f))
    except OSError as e:
        sys.exit(f"start_table.py: {run}: no run folder ({e.strerror}: {run}/metrics.csv)")


def first(rs, column, above):
    """The first iteration whose `column` exceeds `above`."""
    if not rs or column not in rs[0]:
        return "-"
    for r in rs:
        if r[column] and float(r[column]) > above:
            return r["iteration"]
    return "never"


def main():
    args, runs = sys.argv[1:], []
    limits = {"--kl": 0.01, "--spread": 0.1, "--log-pi": 0.18, "--return": 300.0}
    while args:
        a = args.pop(0)
        if a in ("-h", "--help"):
            print(__doc__)
            return
        if a in limits:
            try:
                limits[a] = float(args.pop(0))
            except (IndexError, ValueError):
                sys.exit(f"start_table.py: {a} needs a number")
        elif "=" not in a:
            sys.exit(f"start_table.py: '{a}' is not NAME=RUN_DIR\n{__doc__}")
        else:
            name, _, run = a.partition("=")
            runs.append((name, rows(run)))
    if not runs:
        sys.exit(__doc__)
    kl, spread, log_pi, ret = limits.values()
    head = ["run", "iterations", f"KL > {kl:g}", f"belief spread > {spread:g}",
            f"log_pi + {log_pi:g}", f"test return > {ret:g}", "final test return"]
    print("| " + " | ".join(head) + " |\n|" + "---|" * len(head))
    for name, rs in runs:
        klc = "kl_global" if rs and "kl_global" in rs[0] else "kl"
        start = float(rs[0]["log_pi"]) + log_pi if rs and "log_pi" in rs[0] else 0.0
        final = [r["test_return"] for r in rs if r.get("test_return")]
        cells = [name, str(len(rs)), first(rs, klc, kl), first(rs, "belief_spread", spread),
                 first(rs, "log_pi", start), first(rs, "test_return", ret),
                 f"{float(final[-1]):.1f}" if final else "-"]
        print("| " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
