#!/usr/bin/env python3
"""One claim of the paper at the reduced scale: runs its sweep, reports it, states the verdict.

    claim.py DIR "TITLE" CLAIM... [--report-only] [--jobs N]

DIR holds spec.json (an `ocean sweep` spec whose axes are seed and agent, or seed and another
axis) and, optionally, reading.md (what the numbers say, written by hand) and paper.md (the
paper's own numbers for this claim). CLAIM is `A>B` (A above B) or `A=B` (about equal); B may
be `best(X,Y,...)`, the group among X, Y, ... with the highest mean final test return. The
script runs `ocean sweep DIR/spec.json` (skipping finished runs; a killed sweep resumes), then
`ocean report DIR/sweep` for the table and plot, and one `ocean report --diff A,B` per claim
and per group against the floors. Every number comes from `ocean report`: the difference of
A and B paired by seed (a seed's runs share its task set), with its 95% bootstrap interval,
read from the test_return.json that `ocean report` writes beside its Markdown.

The verdict of `A>B`: reproduced if the 95% stratified-bootstrap interval of the probability
of improvement P(A > B) (rliable) lies above 0.5, not reproduced if it lies below 0.5,
inconclusive if it holds 0.5. Of `A=B`: inconclusive if it holds 0.5 (consistent with the
claim, not a proof of it), not reproduced otherwise. The paired difference is shown beside it. Writes DIR/README.md, DIR/test_return.{md,json,svg} and DIR/verdicts.json."""
import json
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
OCEAN = os.environ.get("OCEAN", os.path.join(ROOT, "build", "bench", "ocean"))
FLOORS = ("sac-oracle", "sac", "zero-action")


def ocean(*args):
    out = subprocess.run([OCEAN, *args], cwd=ROOT, capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"claim.py: ocean {' '.join(args)}: {out.stderr.strip()}")
    return out.stdout


def report(sweep, out, diff=None, title=None):
    """`ocean report`: its Markdown, and the same numbers from the test_return.json it writes."""
    args = ["report", sweep, "--out", out]
    if diff:
        args += ["--diff", ",".join(diff)]
    if title:
        args += ["--title", title]
    md = ocean(*args)
    return md, json.load(open(os.path.join(ROOT, out, "test_return.json")))


def groups_of(numbers):
    return {g["name"]: g for g in numbers["groups"]}


def paired(sweep, a, b, scratch):
    numbers = report(sweep, scratch, diff=(a, b))[1]
    d, im = numbers["paired"], numbers["improvement"]
    if d is None:
        sys.exit(f"claim.py: {a} and {b} do not share their seeds: no paired difference")
    return {"seeds": d["seeds"], "final": d["final"], "ci": d["final_ci"], "last10": d["last10"],
            "last10_ci": d["last10_ci"], "poi": im["probability"], "poi_ci": im["ci"],
            "seeds_needed": im["seeds_needed"]}


def resolve(name, rows):
    m = re.fullmatch(r"best\((.+)\)", name)
    if not m:
        return name
    names = [n.strip() for n in m.group(1).split(",") if n.strip() in rows]
    return max(names, key=lambda n: rows[n]["final"])


def verdict(kind, poi_ci):
    """From the interval of P(A > B) (rliable's probability of improvement, stratified bootstrap):
    A>B is reproduced above 0.5, not reproduced below, inconclusive when it holds 0.5; A=B is
    inconclusive (consistent) when it holds 0.5, not reproduced otherwise."""
    lo, hi = poi_ci
    if kind == ">":
        return "reproduced" if lo > 0.5 else "not reproduced" if hi < 0.5 else "inconclusive"
    return "inconclusive" if lo <= 0.5 <= hi else "not reproduced"


def needed(r):
    n = r["seeds_needed"]
    return "-" if r["verdict"] != "inconclusive" or n is None else str(n if n == "inf" else int(n))


def main():
    args, flags, jobs, i = [], set(), "2", 1
    while i < len(sys.argv):
        a = sys.argv[i]
        if a == "--jobs" and i + 1 < len(sys.argv):
            jobs, i = sys.argv[i + 1], i + 2
            continue
        (flags.add if a.startswith("--") else args.append)(a)
        i += 1
    if len(args) < 3 or flags - {"--report-only"}:
        sys.exit(__doc__)
    folder, title, claims = os.path.relpath(os.path.abspath(args[0]), ROOT), args[1], args[2:]
    spec, sweep = f"{folder}/spec.json", f"{folder}/sweep"
    if "--report-only" not in flags:
        subprocess.run([OCEAN, "sweep", spec, "--jobs", jobs], cwd=ROOT, check=True)
    scratch = os.path.join("/tmp", f"claim_{os.getpid()}")
    md, numbers = report(sweep, folder, title=f"{title}: test return")
    rows = groups_of(numbers)
    results = []
    for claim in claims:
        m = re.fullmatch(r"(.+?)([>=])(.+)", claim)
        if not m:
            sys.exit(f"claim.py: claim '{claim}': expected A>B or A=B")
        a, kind, b = resolve(m.group(1), rows), m.group(2), resolve(m.group(3), rows)
        d = paired(sweep, a, b, scratch)
        results.append({"claim": claim, "a": a, "b": b, "kind": kind, **d,
                        "verdict": verdict(kind, d["poi_ci"])})
    floors = []
    still = "zero-action" if "zero-action" in rows else None
    for g in rows:
        if still and g != still:
            d = paired(sweep, g, still, scratch)
            floors.append((g, d))
    subprocess.run(["rm", "-rf", scratch])
    json.dump(results, open(f"{folder}/verdicts.json", "w"), indent=2)

    spec_text = open(os.path.join(ROOT, spec)).read()
    log = open(os.path.join(ROOT, sweep, "sweep_log.txt")).read() if os.path.exists(
        os.path.join(ROOT, sweep, "sweep_log.txt")) else "(no sweep log)\n"
    extra = lambda name: open(os.path.join(ROOT, folder, name)).read() if os.path.exists(
        os.path.join(ROOT, folder, name)) else ""
    claim_args = " ".join(f"'{c}'" for c in claims)
    with open(os.path.join(ROOT, folder, "README.md"), "w") as out:
        w = out.write
        w(f"# {title}\n\n")
        w(f"Made by `python3 results/claim.py {folder} \"{title}\" {claim_args}` "
          f"(`--report-only` to rebuild this page from the saved runs): `ocean sweep {spec}` "
          f"(two runs at a time, one thread each; the runs are `sweep/runs/AXES/`, each with its "
          f"config, task set and metrics), then `ocean report`. On a Slurm cluster: "
          f"`ocean sweep {spec} --backend slurm`.\n\n")
        w("```json\n" + spec_text + "```\n\n")
        w("## Machine and wall time (`sweep/sweep_log.txt`)\n\n")
        w("".join("    " + line + "\n" for line in log.splitlines()) + "\n")
        w("## Verdicts\n\n")
        w("Final test return. The verdict reads the probability of improvement P(A > B) over all "
          "pairs of seeds (Agarwal et al. 2021, rliable) and its 95% stratified-bootstrap "
          "interval: `A>B` is reproduced when the interval lies above 0.5, not reproduced below "
          "0.5, inconclusive when it holds 0.5 (then: the seeds per agent that the observed "
          "difference of means would need, two-sided 5% test at power 0.8); `A=B` is "
          "inconclusive (consistent) when it holds 0.5, not reproduced otherwise. Beside it the "
          "difference paired by seed (a seed's runs share its task set) with its 95% bootstrap "
          "interval over seeds.\n\n")
        w("| claim | as run | seeds | P(A > B) | 95% CI | final A - B (paired) | 95% CI | "
          "last-10 A - B | 95% CI | verdict | seeds needed |\n")
        w("|---|---|---|---|---|---|---|---|---|---|---|\n")
        for r in results:
            w(f"| `{r['claim']}` | {r['a']} {r['kind']} {r['b']} | {r['seeds']} | {r['poi']:.2f} | "
              f"[{r['poi_ci'][0]:.2f}, {r['poi_ci'][1]:.2f}] | {r['final']:.2f} | "
              f"[{r['ci'][0]:.2f}, {r['ci'][1]:.2f}] | {r['last10']:.2f} | "
              f"[{r['last10_ci'][0]:.2f}, {r['last10_ci'][1]:.2f}] | **{r['verdict']}** | "
              f"{needed(r)} |\n")
        if floors:
            w("\nEach group against standing still (`zero-action`, paired by seed): did it learn "
              "anything?\n\n| group | final - still | 95% CI | last-10 - still | 95% CI |\n"
              "|---|---|---|---|---|\n")
            for g, d in floors:
                w(f"| {g} | {d['final']:.2f} | [{d['ci'][0]:.2f}, {d['ci'][1]:.2f}] | "
                  f"{d['last10']:.2f} | [{d['last10_ci'][0]:.2f}, {d['last10_ci'][1]:.2f}] |\n")
        w("\n" + extra("reading.md"))
        w("\n## Test-task return\n\n![test return vs env steps](test_return.svg)\n\n")
        w(md)
        w("\n" + extra("paper.md"))
    for r in results:
        print(f"{folder}: {r['a']} {r['kind']} {r['b']}: P(A > B) {r['poi']:.2f} "
              f"[{r['poi_ci'][0]:.2f}, {r['poi_ci'][1]:.2f}], final {r['final']:.2f} "
              f"[{r['ci'][0]:.2f}, {r['ci'][1]:.2f}] -> {r['verdict']}")


if __name__ == "__main__":
    main()
