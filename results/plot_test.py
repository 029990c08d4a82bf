#!/usr/bin/env python3
"""Tests of results/plot.py on synthetic metrics.csv files:  python3 results/plot_test.py"""
import contextlib
import io
import os
import sys
import tempfile
import statistics
import unittest
import xml.etree.ElementTree as ET

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot  # noqa: E402

SVG = "{http://www.w3.org/2000/svg}"


def write_run(root, name, returns, extra_col=True):
    """A run folder with metrics.csv: env_steps 1000, 2000, ...; test_return = returns."""
    d = os.path.join(root, name)
    os.makedirs(d)
    with open(os.path.join(d, "metrics.csv"), "w") as f:
        f.write("env_steps,iteration,test_return" + (",kl\n" if extra_col else "\n"))
        for i, r in enumerate(returns):
            f.write(f"{1000 * (i + 1)},{i + 1},{r}" + (",0.5\n" if extra_col else "\n"))
    return d


class PlotTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.root = self.tmp.name
        # Final values 2, 4, 9: mean 5, sample std sqrt(((−3)² + (−1)² + 4²) / 2) = sqrt(13).
        self.a = [write_run(self.root, f"a{s}", [0, 1, last]) for s, last in enumerate([2, 4, 9])]
        self.b = write_run(self.root, "b0", [-1, -2, -3, -4])

    def tearDown(self):
        self.tmp.cleanup()

    def run_plot(self, *args):
        out, err = io.StringIO(), io.StringIO()
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            rc = plot.main(list(args))
        return rc, out.getvalue(), err.getvalue()

    def test_table_numbers(self):
        md = os.path.join(self.root, "t.md")
        rc, _, err = self.run_plot("--group", "A=" + ",".join(self.a), "--group", f"B={self.b}",
                                   "--table", md)
        self.assertEqual(rc, 0, err)
        with open(md) as f:
            rows = [l for l in f.read().splitlines() if l.startswith("| A") or l.startswith("| B")]
        self.assertEqual(len(rows), 2)
        cells = [c.strip() for c in rows[0].strip("|").split("|")]
        self.assertEqual(cells[:3], ["A", "test_return", "3"])
        self.assertEqual(cells[3], f"5.000 ± {13 ** 0.5:.3f}")
        self.assertEqual(cells[4], "2.000, 4.000, 9.000")
        self.assertEqual(cells[5], f"2.000 ± {statistics.stdev([1, 5 / 3, 10 / 3]):.3f}")  # seed means 1, 5/3, 10/3
        self.assertEqual(cells[6], "3000")
        cells = [c.strip() for c in rows[1].strip("|").split("|")]
        self.assertEqual(cells[2:4], ["1", "-4.000 ± nan"])  # one seed: no std

    def test_svg_is_xml_with_one_curve_per_series(self):
        svg = os.path.join(self.root, "p.svg")
        csv_file = os.path.join(self.b, "metrics.csv")  # a csv file works as well as a folder
        rc, out, err = self.run_plot("--group", "A=" + ",".join(self.a), "--group", f"B={csv_file}",
                                     "--svg", svg, "--band", "std", "--title", "T & <x>",
                                     "--show-seeds")
        self.assertEqual(rc, 0, err)
        self.assertIn("| A | test_return | 3 |", out)  # table on stdout without --table
        root = ET.parse(svg).getroot()
        self.assertEqual(root.tag, SVG + "svg")
        self.assertEqual(len(root.findall(f"{SVG}polyline")), 2 + 3 + 1)  # means, then seeds
        self.assertEqual(len(root.findall(f"{SVG}polygon")), 2)
        texts = [t.text for t in root.iter(SVG + "text")]
        self.assertIn("T & <x>", texts)
        self.assertIn("A", texts)
        self.assertIn("B", texts)

    def test_mean_and_band(self):
        runs = [plot.read_run(d) for d in self.a]
        c = plot.curve(plot.series(runs, "test_return", "env_steps"), "minmax")
        self.assertEqual(c[-1], (3000.0, 5.0, 2.0, 9.0, [2.0, 4.0, 9.0]))
        self.assertEqual(c[1][:4], (2000.0, 1.0, 1.0, 1.0))

    def test_several_metrics(self):
        rc, out, err = self.run_plot("--group", "A=" + ",".join(self.a), "--metric", "test_return,kl")
        self.assertEqual(rc, 0, err)
        self.assertIn("| A | kl | 3 | 0.500 ± 0.000 | 0.500, 0.500, 0.500 | 0.500 ± 0.000 |", out)

    def test_errors_are_one_line(self):
        rc, _, err = self.run_plot("--group", "A=" + os.path.join(self.root, "missing"))
        self.assertEqual(rc, 2)
        self.assertRegex(err, r"^plot.py: error: no such run folder or metrics file: .*missing\n$")
        rc, _, err = self.run_plot("--group", f"A={self.a[0]}", "--metric", "nope")
        self.assertEqual(rc, 2)
        self.assertRegex(err, r"^plot.py: error: metric 'nope' not in .*metrics.csv \(columns: .*\)\n$")
        rc, _, err = self.run_plot("--group", "no-equals-sign")
        self.assertEqual(rc, 2)
        self.assertEqual(err.count("\n"), 1)

    def test_nice_ticks_cover_range(self):
        for lo, hi in [(0, 1), (-17.3, -5.2), (18000, 218000), (0, 0), (0.001, 0.0013)]:
            t = plot.nice_ticks(lo, hi)
            self.assertLessEqual(t[0], lo)
            self.assertGreaterEqual(t[-1], hi)
            self.assertTrue(3 <= len(t) <= 12, t)


if __name__ == "__main__":
    unittest.main()
