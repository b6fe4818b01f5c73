"""Figures 4, 5 and 7 of the paper from the shear series: q/p, the volumetric strain
and the coordination number against the shear strain, one curve per sample. A
sample's replicas (runs named <sample>-r<k>) are drawn as their mean with a band of
one standard deviation, on the eps_q range they all reach."""
import argparse
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from outputs import (add_figure_arguments, figure_arguments, open_polyshear_h5, provenance_of_h5,  # noqa: E402
                     run, sample_arguments, save_figure)

STYLE = {"S1": dict(color="C3", label="S1 (polyhedra)"), "S2": dict(color="C0", label="S2 (spheres)")}
FIGURES = {
    "fig04": ("q_over_p", r"$q/p$ (all contacts, walls included)"),
    "fig05": ("epsp", r"$\varepsilon_p$"),
    "fig07": ("z", r"$z$"),
}


def read_series(path):
    with open_polyshear_h5(path, "shear") as handle:
        series = handle["series"]
        table = {name: series[name][()] for name in ("epsq", "epsp", "p", "q", "z")}
    if len(table["epsq"]) == 0:
        raise SystemExit(f"error: {path}: the series is empty")
    with np.errstate(divide="ignore", invalid="ignore"):
        table["q_over_p"] = np.where(table["p"] > 0, table["q"] / table["p"], np.nan)
    return table


def replica_statistics(tables, quantity, points=400):
    """(eps_q, mean, standard deviation) of one quantity over a sample's replicas,
    each interpolated onto a common eps_q grid; the deviation is None for one replica."""
    if len(tables) == 1:
        return tables[0]["epsq"], tables[0][quantity], None
    top = min(float(np.nanmax(table["epsq"])) for table in tables)
    bottom = max(float(np.nanmin(table["epsq"])) for table in tables)
    grid = np.linspace(bottom, top, points)
    curves = []
    for table in tables:
        order = np.argsort(table["epsq"], kind="stable")
        curves.append(np.interp(grid, table["epsq"][order], table[quantity][order]))
    curves = np.array(curves)
    return grid, curves.mean(axis=0), curves.std(axis=0, ddof=1)


def group_replicas(runs):
    """{sample: [its runs' tables]} from {run name: table}, in first-seen order."""
    samples = {}
    for run_name, table in runs.items():
        samples.setdefault(run_name.split("-r")[0], []).append(table)
    return samples


def series_figure(runs, quantity, label):
    figure, axes = plt.subplots(figsize=(4.5, 3.4))
    for sample, tables in group_replicas(runs).items():
        style = dict(STYLE.get(sample, dict(label=sample)))
        if len(tables) > 1:
            style["label"] += f", mean of {len(tables)} $\\pm$ s.d."
        epsq, mean, spread = replica_statistics(tables, quantity)
        axes.plot(epsq, mean, linewidth=1.2, **style)
        if spread is not None:
            axes.fill_between(epsq, mean - spread, mean + spread, color=style.get("color"), alpha=0.25, linewidth=0)
    axes.set_xlabel(r"$\varepsilon_q$")
    axes.set_ylabel(label)
    axes.legend(fontsize=8)
    figure.tight_layout()
    return figure


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--sample", nargs=2, action="append", metavar=("NAME", "SHEAR_H5"), required=True,
                        help="a run's name (S1, S2, or a replica S1-r2 ...) and its shear file; repeatable")
    parser.add_argument("--figure", choices=sorted(FIGURES), required=True)
    add_figure_arguments(parser)
    args = parser.parse_args(argv)
    samples = {name: read_series(path) for name, path in args.sample}
    provenance = {name: provenance_of_h5(path).get("git_commit", "") for name, path in args.sample}
    quantity, label = FIGURES[args.figure]
    save_figure(series_figure(samples, quantity, label), args.output, {"git_commit": provenance}, args.dpi)


def from_snakemake(rule):
    return sample_arguments(rule) + ["--figure", rule.params.figure] + figure_arguments(rule)


if __name__ == "__main__":
    run(main, from_snakemake, globals())
