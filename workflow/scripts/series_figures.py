"""Figures 4, 5 and 7 of the paper from the shear series: q/p, the volumetric strain
and the coordination number against the shear strain, one curve per sample."""
import argparse
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from outputs import open_polyshear_h5, provenance_of_h5, figure_arguments, run, sample_arguments, save_figure  # noqa: E402

STYLE = {"S1": dict(color="C3", label="S1 (polyhedra)"), "S2": dict(color="C0", label="S2 (spheres)")}
FIGURES = {
    "fig04": ("q_over_p", r"$q/p$"),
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


def series_figure(samples, quantity, label):
    figure, axes = plt.subplots(figsize=(4.5, 3.4))
    for sample, table in samples.items():
        axes.plot(table["epsq"], table[quantity], linewidth=1.2, **STYLE.get(sample, dict(label=sample)))
    axes.set_xlabel(r"$\varepsilon_q$")
    axes.set_ylabel(label)
    axes.legend(fontsize=8)
    figure.tight_layout()
    return figure


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--sample", nargs=2, action="append", metavar=("NAME", "SHEAR_H5"), required=True,
                        help="a sample's name (S1, S2) and its shear file; repeatable")
    parser.add_argument("--figure", choices=sorted(FIGURES), required=True)
    parser.add_argument("--dpi", type=int, default=200)
    parser.add_argument("--output", action="append", required=True, help="figure file (.png or .pdf); repeatable")
    args = parser.parse_args(argv)
    samples = {name: read_series(path) for name, path in args.sample}
    provenance = {name: provenance_of_h5(path).get("git_commit", "") for name, path in args.sample}
    quantity, label = FIGURES[args.figure]
    save_figure(series_figure(samples, quantity, label), args.output, {"git_commit": provenance}, args.dpi)


def from_snakemake(rule):
    return sample_arguments(rule) + ["--figure", rule.params.figure] + figure_arguments(rule)


if __name__ == "__main__":
    run(main, from_snakemake, globals())
