"""Figure 6 of the paper from the series tables: the stress-dilatancy diagram, the
friction angle phi against the dilation angle psi along the whole test, one curve
per sample.

    sin phi = 3q / (2p + q)        (the paper's q = (sigma1 - sigma3)/3)
    sin psi = d eps_p / d eps_q

The derivative d eps_p / d eps_q at each point of the series is the slope of the
ordinary least-squares line through all the points whose eps_q lies within +-w of
that point's (w = --window, default 0.02): exact for a quadratic eps_p(eps_q) where
the window holds points placed symmetrically about the centre, one-sided (and so
first-order) near the ends of the test. Points whose window holds fewer than three
points, or no spread in eps_q, have no psi and are left out, as are points with
p <= 0 or |sin| > 1. Both angles are drawn in degrees."""
import argparse
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from outputs import (add_figure_arguments, figure_arguments, provenance_of_csv, read_table, run,  # noqa: E402
                     sample_arguments, save_figure)

COLUMNS = ["epsq", "epsp", "p", "q"]
STYLE = {"S1": dict(color="C3", marker="o", label="S1 (polyhedra)"),
         "S2": dict(color="C0", marker="s", label="S2 (spheres)")}
DEFAULT_WINDOW = 0.02


def read_series(path):
    table = read_table(path, COLUMNS, "series")
    table = table[COLUMNS].apply(pd.to_numeric, errors="coerce").dropna()
    if table.empty:
        raise SystemExit(f"error: {path}: the series is empty")
    return table


def friction_angle(p, q):
    """phi in degrees from sin phi = 3q/(2p+q); NaN where p <= 0 or |sin phi| > 1."""
    p, q = np.asarray(p, dtype=float), np.asarray(q, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        sine = np.where(p > 0, 3 * q / (2 * p + q), np.nan)
    sine = np.where(np.abs(sine) <= 1, sine, np.nan)
    return np.degrees(np.arcsin(sine))


def local_slope(x, y, window):
    """d y / d x at each x: the least-squares slope through the points within +-window
    in x (NaN where fewer than three points or no spread in x)."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    slope = np.full(len(x), np.nan)
    reach = window * (1 + 1e-9)  # a point exactly at +-window, up to rounding, is in
    for i, centre in enumerate(x):
        inside = np.abs(x - centre) <= reach
        if inside.sum() < 3:
            continue
        u = x[inside] - x[inside].mean()
        spread = np.dot(u, u)
        if spread <= 0:
            continue
        slope[i] = np.dot(u, y[inside] - y[inside].mean()) / spread
    return slope


def dilation_angle(epsq, epsp, window):
    """psi in degrees from sin psi = d eps_p / d eps_q; NaN where undefined or |sin| > 1."""
    sine = local_slope(epsq, epsp, window)
    with np.errstate(invalid="ignore"):
        sine = np.where(np.abs(sine) <= 1, sine, np.nan)
    return np.degrees(np.arcsin(sine))


def angles(table, window):
    return dilation_angle(table["epsq"], table["epsp"], window), friction_angle(table["p"], table["q"])


def stress_dilatancy_figure(samples, window):
    figure, axes = plt.subplots(figsize=(4.5, 3.4))
    for sample, table in samples.items():
        psi, phi = angles(table, window)
        keep = np.isfinite(psi) & np.isfinite(phi)
        style = dict(STYLE.get(sample, dict(marker="^", label=sample)))
        axes.plot(psi[keep], phi[keep], linewidth=0.8, markersize=2.5, **style)
    axes.axvline(0, color="0.7", linewidth=0.6, zorder=0)
    axes.set_xlabel(r"$\psi$ (°)")
    axes.set_ylabel(r"$\varphi$ (°)")
    axes.set_title(rf"window $\pm${window:g} in $\varepsilon_q$", fontsize=8)
    axes.legend(fontsize=8)
    figure.tight_layout()
    return figure


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--sample", nargs=2, action="append", metavar=("NAME", "SERIES_CSV"), required=True,
                        help="a sample's name (S1, S2) and its series table; repeatable")
    parser.add_argument("--window", type=float, default=DEFAULT_WINDOW,
                        help="half-width w in eps_q of the least-squares window for d eps_p/d eps_q "
                             f"(default {DEFAULT_WINDOW})")
    add_figure_arguments(parser)
    args = parser.parse_args(argv)
    if not args.window > 0:
        raise SystemExit(f"error: --window {args.window}: must be positive")
    samples = {name: read_series(path) for name, path in args.sample}
    provenance = {name: provenance_of_csv(path).get("program", "") for name, path in args.sample}
    provenance["window"] = str(args.window)
    save_figure(stress_dilatancy_figure(samples, args.window), args.output, provenance, args.dpi)


def from_snakemake(rule):
    return sample_arguments(rule) + ["--window", rule.params.window] + figure_arguments(rule)


if __name__ == "__main__":
    run(main, from_snakemake, globals())
