#!/usr/bin/python3
"""Whole tests of a solver change: the same compressed packings sheared by an old and a
new build, compared within the packing-to-packing scatter (issue 14: "nothing of the
physics may move").

  bench/solver_whole_tests.py --pair NAME OLD.h5 NEW.h5 [--pair ...] [--figure F.png]
                              [--csv T.csv] [--window 0.2 0.3] [--cap 1000]

Each --pair is one packing (a seed) sheared by both builds (shear.h5 files). For each
run it reads the series and prints, over the vertical-strain window (default 20-30 %,
the critical state): the mean q/p, the mean z, eps_p at the window's end, the mean NLGS
sweeps and the share of steps at the cap, and the mean natural-map residual when the
file has it (files from before that column have none). Then, per quantity, the mean
over packings of new - old and the packings' own scatter (the sample standard
deviation of the old build's values across packings): a change is inside the scatter
when |mean difference| <= that standard deviation; and the paired t test (compare(),
the trade study's paired_effect): whether the packings resolve a bias of new against
old at 5 %. With --figure it draws q/p, eps_p
and z against eps_q for every run (old dashed, new solid, one colour per packing).
Run with /usr/bin/python3 (Debian's h5py, numpy, matplotlib).
"""
import argparse
import csv
import math
import statistics
import sys

from pathlib import Path

import h5py
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "workflow" / "scripts"))
from tradeoff_table import paired_effect  # noqa: E402


def series(path):
    with h5py.File(path, "r") as handle:
        group = handle["series"]
        data = {name: group[name][()] for name in ("vertical_strain", "epsq", "epsp", "p", "q", "z", "sweeps")}
        data["natural_residual"] = group["natural_residual"][()] if "natural_residual" in group else None
    return data


def window_values(data, window, cap):
    strain = data["vertical_strain"]
    inside = (strain >= window[0]) & (strain <= window[1])
    if not inside.any():
        raise SystemExit(f"no series row within vertical strain {window[0]}-{window[1]}")
    end = np.flatnonzero(strain <= window[1])[-1]
    values = {
        "q_over_p": float(np.mean(data["q"][inside] / data["p"][inside])),
        "z": float(np.mean(data["z"][inside])),
        "epsp_end": float(data["epsp"][end]),
        "sweeps": float(np.mean(data["sweeps"])),
        "capped": float(np.mean(data["sweeps"] >= cap)),
    }
    residual = data["natural_residual"]
    values["natural_residual"] = float(np.mean(residual[inside])) if residual is not None else math.nan
    return values


def compare(old, new):
    """One quantity over the packings, old and new paired by packing: the mean of new - old;
    the scatter, the sample s.d. of the old values (the issue's yardstick: inside when the
    mean difference is within it); and the trade study's paired test (tradeoff_table's
    paired_effect: the 95 % Student interval of the mean difference, n - 1 degrees of
    freedom): a bias is resolved when the mean difference lies outside that interval.
    The standard error (s.d. of the differences over sqrt(n)) is given beside it."""
    if len(old) != len(new) or len(old) < 2:
        raise ValueError("compare: old and new paired, two packings at least")
    differences = [n - o for n, o in zip(new, old)]
    difference, interval, _ = paired_effect(differences, 0.0)
    scatter = statistics.stdev(old)
    return {
        "difference": difference,
        "scatter": scatter,
        "inside": abs(difference) <= scatter,
        "standard_error": statistics.stdev(differences) / math.sqrt(len(differences)),
        "interval": interval,
        "bias": abs(difference) > interval,
    }


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--pair", nargs=3, action="append", metavar=("NAME", "OLD", "NEW"), required=True)
    parser.add_argument("--window", nargs=2, type=float, default=(0.2, 0.3))
    parser.add_argument("--cap", type=int, default=1000, help="the sweep cap of both runs")
    parser.add_argument("--figure")
    parser.add_argument("--csv")
    args = parser.parse_args()
    if len(args.pair) < 2:
        parser.error("two --pair at least: the verdicts need the packings' scatter")

    rows = []
    runs = {}
    for name, old, new in args.pair:
        for build, path in (("old", old), ("new", new)):
            data = series(path)
            runs[(name, build)] = data
            rows.append({"packing": name, "build": build, **window_values(data, args.window, args.cap)})
    quantities = ("q_over_p", "z", "epsp_end", "sweeps", "capped", "natural_residual")
    print(f"window: vertical strain {args.window[0]}-{args.window[1]}")
    print(f"{'packing':<14}{'build':<6}" + "".join(f"{q:>18}" for q in quantities))
    for row in rows:
        print(f"{row['packing']:<14}{row['build']:<6}" + "".join(f"{row[q]:>18.5g}" for q in quantities))
    print("\nnew - old, mean over packings, against the packings' scatter (s.d. of the old values),")
    print("and the paired difference's standard error (s.d. of new - old over the packings / sqrt(n)):")
    for quantity in ("q_over_p", "z", "epsp_end"):
        old = [r[quantity] for r in rows if r["build"] == "old"]
        new = [r[quantity] for r in rows if r["build"] == "new"]
        verdict = compare(old, new)
        print(f"  {quantity:<10} {verdict['difference']:+.5f}  (scatter {verdict['scatter']:.5f}): "
              f"{'inside' if verdict['inside'] else 'OUTSIDE'} the scatter;  s.e. {verdict['standard_error']:.5f}, "
              f"95 % interval {verdict['interval']:.5f}: {'a bias' if verdict['bias'] else 'no bias'} resolved")
    if args.csv:
        with open(args.csv, "w", newline="") as handle:
            writer = csv.DictWriter(handle, fieldnames=["packing", "build", *quantities])
            writer.writeheader()
            writer.writerows(rows)
    if args.figure:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        figure, axes = plt.subplots(1, 3, figsize=(13, 3.8))
        for index, (name, _, _) in enumerate(args.pair):
            colour = f"C{index}"
            for build, style in (("old", "--"), ("new", "-")):
                data = runs[(name, build)]
                axes[0].plot(data["epsq"], data["q"] / data["p"], style, color=colour, lw=0.8, label=f"{name} {build}")
                axes[1].plot(data["epsq"], data["epsp"], style, color=colour, lw=0.8)
                axes[2].plot(data["epsq"], data["z"], style, color=colour, lw=0.8)
        for axis, label in zip(axes, ("q/p", r"$\varepsilon_p$", "z")):
            axis.set_xlabel(r"$\varepsilon_q$")
            axis.set_ylabel(label)
        axes[0].legend(fontsize=6)
        figure.tight_layout()
        figure.savefig(args.figure, dpi=150)
    return 0


if __name__ == "__main__":
    sys.exit(main())
