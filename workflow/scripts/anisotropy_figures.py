"""Figures 12 and 13 of the paper from `polyshear analyze`'s snapshot tables:
the anisotropies a, a_l, a_n, a_t against the shear strain, and the measured q/p
against the stress-force-fabric prediction (2/5)(a + a_l + a_n + a_t)."""
import argparse
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from outputs import (add_figure_arguments, figure_arguments, provenance_of_csv, read_table, run,  # noqa: E402
                     sample_arguments, save_figure)

COLUMNS = ["epsq", "q_over_p", "a", "a_l", "a_n", "a_t", "prediction"]
MARKERS = {"S1": "o", "S2": "s"}


def read_snapshots(path):
    table = read_table(path, COLUMNS, "snapshot")
    return table.sort_values("epsq")


def anisotropy_figure(samples):
    figure, axes = plt.subplots(figsize=(4.8, 3.6))
    for sample, table in samples.items():
        for column, colour, label in (("a", "C0", "$a$"), ("a_l", "C1", r"$a_\ell$"),
                                      ("a_n", "C2", "$a_n$"), ("a_t", "C3", "$a_t$")):
            axes.plot(table["epsq"], table[column], marker=MARKERS.get(sample, "^"), color=colour,
                      label=f"{label} {sample}", linewidth=1)
    axes.set_xlabel(r"$\varepsilon_q$")
    axes.set_ylabel("anisotropy")
    axes.legend(fontsize=7, ncol=2)
    figure.tight_layout()
    return figure


def prediction_figure(samples):
    figure, axes = plt.subplots(figsize=(4.8, 3.6))
    for sample, table in samples.items():
        line = axes.plot(table["epsq"], table["q_over_p"], marker=MARKERS.get(sample, "^"), label=f"$q/p$ {sample} (particle pairs)")
        axes.plot(table["epsq"], table["prediction"], linestyle="--", color=line[0].get_color(),
                  label=rf"$\frac{{2}}{{5}}(a+a_\ell+a_n+a_t)$ {sample}")
    axes.set_xlabel(r"$\varepsilon_q$")
    axes.set_ylabel(r"$q/p$")
    axes.legend(fontsize=7)
    figure.tight_layout()
    return figure


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--sample", nargs=2, action="append", metavar=("NAME", "SNAPSHOTS_CSV"), required=True)
    parser.add_argument("--figure", choices=["fig12", "fig13"], required=True)
    add_figure_arguments(parser)
    args = parser.parse_args(argv)
    samples = {name: read_snapshots(path) for name, path in args.sample}
    draw = anisotropy_figure if args.figure == "fig12" else prediction_figure
    provenance = {name: provenance_of_csv(path).get("program", "") for name, path in args.sample}
    save_figure(draw(samples), args.output, provenance, args.dpi)


def from_snakemake(rule):
    return sample_arguments(rule) + ["--figure", rule.params.figure] + figure_arguments(rule)


if __name__ == "__main__":
    run(main, from_snakemake, globals())
