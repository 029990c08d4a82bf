#!/usr/bin/env python3
"""Plot and tabulate `ocean train` runs: pure Python 3, standard library only.

    python3 results/plot.py --group PEARL=runs/a-s0,runs/a-s1 --group OCEAN=runs/b-s0 \
        [--metric test_return[,other...]] [--x env_steps] [--band minmax|std] \
        [--svg out.svg] [--table out.md] [--title TEXT]

Each path is a run folder holding metrics.csv, or a metrics CSV file itself. Every
(group, metric) pair becomes one curve: the mean over the group's runs (seeds) at each x value
present in all of them, with a shaded min-max (or +-1 std) band. The Markdown table gives each
pair's final value (each run's last row): mean +- sample std over seeds, the per-seed values and
the number of seeds. Without --table the table goes to stdout.
"""
import argparse
import csv
import math
import os
import statistics
import sys
from xml.sax.saxutils import escape

COLORS = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf"]


class PlotError(Exception):
    pass


def read_run(path):
    """Rows of one run as a list of {column: float or None}, and the file it came from."""
    csv_path = os.path.join(path, "metrics.csv") if os.path.isdir(path) else path
    if not os.path.isfile(csv_path):
        raise PlotError(f"no such run folder or metrics file: {path}")
    with open(csv_path, newline="") as f:
        reader = csv.DictReader(f)
        rows = []
        for raw in reader:
            row = {}
            for k, v in raw.items():
                try:
                    row[k] = float(v)
                except (TypeError, ValueError):
                    row[k] = None
            rows.append(row)
        columns = reader.fieldnames or []
    if not rows:
        raise PlotError(f"{csv_path} has no rows")
    return rows, columns, csv_path


def series(runs, metric, x_key):
    """Per-run {x: value} for one metric; raises on a missing column."""
    out = []
    for rows, columns, csv_path in runs:
        for key in (x_key, metric):
            if key not in columns:
                raise PlotError(f"metric '{key}' not in {csv_path} (columns: {', '.join(columns)})")
        points = {r[x_key]: r[metric] for r in rows if r[x_key] is not None and r[metric] is not None}
        if not points:
            raise PlotError(f"metric '{metric}' has no values in {csv_path}")
        out.append(points)
    return out


def curve(per_run, band):
    """(x, mean, low, high, per-run values) at the x values shared by all runs."""
    xs = sorted(set.intersection(*(set(p) for p in per_run)))
    pts = []
    for x in xs:
        vals = [p[x] for p in per_run]
        m = statistics.fmean(vals)
        if band == "std":
            s = statistics.stdev(vals) if len(vals) > 1 else 0.0
            lo, hi = m - s, m + s
        else:
            lo, hi = min(vals), max(vals)
        pts.append((x, m, lo, hi, vals))
    return pts


def nice_ticks(lo, hi, n=6):
    """About n round tick values covering [lo, hi]."""
    if hi <= lo:
        lo, hi = lo - 1.0, hi + 1.0
    raw = (hi - lo) / n
    mag = 10 ** math.floor(math.log10(raw))
    step = next(m * mag for m in (1, 2, 2.5, 5, 10) if m * mag >= raw)
    first = math.floor(lo / step) * step
    ticks, t = [], first
    while t <= hi + 1e-9 * step:
        ticks.append(round(t, 12))
        t += step
    if ticks[-1] < hi:
        ticks.append(round(t, 12))
    return ticks


def fmt(v, scale=None):
    """Tick/number label; `scale` (the axis's largest magnitude) picks one suffix per axis."""
    a = abs(v) if scale is None else scale
    if a >= 1e6:
        return f"{v / 1e6:g}M"
    if a >= 1e4:
        return f"{v / 1e3:g}k"
    return f"{v:g}"


def svg_plot(curves, title, x_label, y_label, band, show_seeds=False):
    """curves: list of (label, curve(...) points). Returns SVG text."""
    band_text = "band: min-max over seeds" if band == "minmax" else "band: mean +- 1 std over seeds"
    if show_seeds:
        band_text += "; dashed: seeds"
    lw = 24 + 7 * max(len(band_text), *(len(lab) for lab, _ in curves))  # legend width
    pw, ph, L, T, B = 600, 360, 80, 50, 60
    W, H = L + pw + lw + 30, T + ph + B
    allx = [p[0] for _, c in curves for p in c]
    ally = [v for _, c in curves for p in c for v in p[1:4]]
    xt, yt = nice_ticks(min(allx), max(allx)), nice_ticks(min(ally), max(ally))
    x0, x1, y0, y1 = xt[0], xt[-1], yt[0], yt[-1]
    xs, ys = max(abs(x0), abs(x1)), max(abs(y0), abs(y1))
    X = lambda x: L + (x - x0) / (x1 - x0) * pw
    Y = lambda y: T + ph - (y - y0) / (y1 - y0) * ph
    o = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" viewBox="0 0 {W} {H}" '
         'font-family="sans-serif" font-size="12">',
         f'<rect width="{W}" height="{H}" fill="white"/>',
         f'<text x="{L + pw / 2}" y="28" text-anchor="middle" font-size="16">{escape(title)}</text>']
    for t in xt:
        o.append(f'<line x1="{X(t):.1f}" y1="{T}" x2="{X(t):.1f}" y2="{T + ph}" stroke="#e5e5e5"/>')
        o.append(f'<text x="{X(t):.1f}" y="{T + ph + 18}" text-anchor="middle">{fmt(t, xs)}</text>')
    for t in yt:
        o.append(f'<line x1="{L}" y1="{Y(t):.1f}" x2="{L + pw}" y2="{Y(t):.1f}" stroke="#e5e5e5"/>')
        o.append(f'<text x="{L - 6}" y="{Y(t) + 4:.1f}" text-anchor="end">{fmt(t, ys)}</text>')
    o.append(f'<rect x="{L}" y="{T}" width="{pw}" height="{ph}" fill="none" stroke="black"/>')
    o.append(f'<text x="{L + pw / 2}" y="{H - 15}" text-anchor="middle" font-size="14">{escape(x_label)}</text>')
    o.append(f'<text transform="translate(20,{T + ph / 2}) rotate(-90)" text-anchor="middle" '
             f'font-size="14">{escape(y_label)}</text>')
    for i, (label, c) in enumerate(curves):
        col = COLORS[i % len(COLORS)]
        upper = " ".join(f"{X(p[0]):.1f},{Y(p[3]):.1f}" for p in c)
        lower = " ".join(f"{X(p[0]):.1f},{Y(p[2]):.1f}" for p in reversed(c))
        o.append(f'<polygon points="{upper} {lower}" fill="{col}" fill-opacity="0.18" stroke="none"/>')
        for k in range(len(c[0][4]) if show_seeds else 0):
            seed_line = " ".join(f"{X(p[0]):.1f},{Y(p[4][k]):.1f}" for p in c)
            o.append(f'<polyline points="{seed_line}" fill="none" stroke="{col}" stroke-width="0.8" '
                     'stroke-opacity="0.6" stroke-dasharray="3,2"/>')
        line = " ".join(f"{X(p[0]):.1f},{Y(p[1]):.1f}" for p in c)
        o.append(f'<polyline points="{line}" fill="none" stroke="{col}" stroke-width="2"/>')
    lx, ly = L + pw + 15, T
    o.append(f'<rect x="{lx}" y="{ly}" width="{lw}" height="{20 * len(curves) + 26}" fill="white" '
             'fill-opacity="0.85" stroke="#999"/>')
    for i, (label, _) in enumerate(curves):
        yy = ly + 16 + 20 * i
        o.append(f'<line x1="{lx + 6}" y1="{yy - 4}" x2="{lx + 26}" y2="{yy - 4}" '
                 f'stroke="{COLORS[i % len(COLORS)]}" stroke-width="3"/>')
        o.append(f'<text x="{lx + 32}" y="{yy}">{escape(label)}</text>')
    o.append(f'<text x="{lx + 6}" y="{ly + 16 + 20 * len(curves)}" fill="#555">{band_text}</text>')
    o.append("</svg>")
    return "\n".join(o) + "\n"


def mean_std(vals):
    s = statistics.stdev(vals) if len(vals) > 1 else float("nan")
    return f"{statistics.fmean(vals):.3f} ± {s:.3f}"


def table(rows, x_key, window):
    """rows: (label, metric, per-run {x: value}) triples. Returns Markdown."""
    out = [f"| group | metric | seeds | final (mean ± std) | per seed | last {window} rows (mean ± std) "
           f"| {x_key} at end |", "|---|---|---|---|---|---|---|"]
    for label, metric, per_run in rows:
        ends = [sorted(p.items())[-window:] for p in per_run]
        finals = [e[-1][1] for e in ends]
        windows = [statistics.fmean(v for _, v in e) for e in ends]
        per = ", ".join(f"{v:.3f}" for v in finals)
        xs = ", ".join(sorted({fmt(e[-1][0]) for e in ends}))
        out.append(f"| {label} | {metric} | {len(finals)} | {mean_std(finals)} | {per} "
                   f"| {mean_std(windows)} | {xs} |")
    out.append("")
    out.append(f"final = each seed's last row; last {window} rows = each seed's mean over its last {window} "
               "rows, then mean ± std over seeds; std = sample standard deviation over seeds (n - 1).")
    return "\n".join(out) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--group", action="append", required=True, metavar="LABEL=PATH[,PATH...]")
    ap.add_argument("--metric", default="test_return", help="column(s), comma separated")
    ap.add_argument("--x", default="env_steps", help="x-axis column")
    ap.add_argument("--band", choices=["minmax", "std"], default="minmax")
    ap.add_argument("--svg", help="write the plot here")
    ap.add_argument("--table", help="write the Markdown table here (default: stdout)")
    ap.add_argument("--title", help="plot title")
    ap.add_argument("--window", type=int, default=10, help="rows averaged in the table's last-rows column")
    ap.add_argument("--show-seeds", action="store_true", help="also draw each seed's curve, dashed")
    a = ap.parse_args(argv)
    try:
        metrics = [m for m in a.metric.split(",") if m]
        groups = []
        for g in a.group:
            label, sep, paths = g.partition("=")
            if not sep or not label or not paths:
                raise PlotError(f"--group wants LABEL=PATH[,PATH...], got '{g}'")
            groups.append((label, [read_run(p) for p in paths.split(",") if p]))
        curves, rows = [], []
        for label, runs in groups:
            for metric in metrics:
                per_run = series(runs, metric, a.x)
                name = label if len(metrics) == 1 else (metric if len(groups) == 1 else f"{label}: {metric}")
                c = curve(per_run, a.band)
                if not c:
                    raise PlotError(f"group '{label}': its runs share no {a.x} values for '{metric}'")
                curves.append((name, c))
                rows.append((label, metric, per_run))
        md = table(rows, a.x, max(1, a.window))
        if a.table:
            with open(a.table, "w") as f:
                f.write(md)
        else:
            sys.stdout.write(md)
        if a.svg:
            title = a.title or f"{', '.join(metrics)} vs {a.x}"
            with open(a.svg, "w") as f:
                f.write(svg_plot(curves, title, a.x, metrics[0] if len(metrics) == 1 else "value", a.band,
                                 a.show_seeds))
    except (PlotError, OSError) as e:
        print(f"plot.py: error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
