"""Figures 16, 17, 18 and 21 of the paper from `polyshear analyze`'s snapshot tables:
the contact classes of a polyhedra packing, simple (s), double (d) and triple (t),
against the shear strain eps_q (paper section 7, definitions in docs/file-formats.md).

  fig16  partial shear stresses q_s/p, q_d/p, q_t/p and their sum (s+d+t) = q/p
  fig17  proportions k_s, k_d, k_t (dashed) and relative mean forces f_s, f_d, f_t (full)
  fig18  signed partial fabric anisotropies a'_s, a'_d, a'_t
  fig21  proportions in the strong (f_n > <f_n>) and weak networks, k_i^S (full) and
         k_i^W (dashed)

The paper draws these for S1 only (spheres have simple contacts only); every sample
given is drawn, a second one with open markers."""
import argparse
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from outputs import (add_figure_arguments, figure_arguments, provenance_of_csv, read_table, run,  # noqa: E402
                     sample_arguments, save_figure)

CLASSES = ("s", "d", "t")
COLOUR = {"s": "C3", "d": "C2", "t": "C0", "sdt": "k"}  # the paper's red, green, blue
MARKER = {"S1": "o", "S2": "s"}
FIGURES = {
    "fig16": ["q_s_over_p", "q_d_over_p", "q_t_over_p", "q_over_p"],
    "fig17": ["k_s", "k_d", "k_t", "f_s", "f_d", "f_t"],
    "fig18": ["a_prime_s", "a_prime_d", "a_prime_t"],
    "fig21": ["k_s_strong", "k_d_strong", "k_t_strong", "k_s_weak", "k_d_weak", "k_t_weak"],
}


def read_snapshots(path, figure):
    table = read_table(path, ["epsq"] + FIGURES[figure], "snapshot")
    return table.sort_values("epsq")


def line(axes, table, column, colour, label, sample, index, dashed=False):
    filled = index == 0
    axes.plot(table["epsq"], table[column], color=colour, linestyle="--" if dashed else "-", linewidth=1,
              marker=MARKER.get(sample, "^"), markersize=3.5, markerfacecolor=colour if filled else "none",
              label=label if index == 0 else f"{label} {sample}")


def partial_stress_figure(samples):
    figure, axes = plt.subplots(figsize=(4.8, 3.6))
    for index, (sample, table) in enumerate(samples.items()):
        for c in CLASSES:
            line(axes, table, f"q_{c}_over_p", COLOUR[c], f"${c}$", sample, index)
        line(axes, table, "q_over_p", COLOUR["sdt"], "$s+d+t$", sample, index)
    axes.set_ylabel(r"$q_i/p$")
    return figure, axes


def proportions_figure(samples):
    figure, axes = plt.subplots(figsize=(4.8, 3.6))
    for index, (sample, table) in enumerate(samples.items()):
        for c in CLASSES:
            line(axes, table, f"k_{c}", COLOUR[c], f"$k_{c}$", sample, index, dashed=True)
            line(axes, table, f"f_{c}", COLOUR[c], f"$f_{c}$", sample, index)
    axes.set_ylabel(r"$k_i$ (dashed), $f_i$ (full)")
    axes.set_ylim(bottom=0)
    return figure, axes


def signed_anisotropy_figure(samples):
    figure, axes = plt.subplots(figsize=(4.8, 3.6))
    for index, (sample, table) in enumerate(samples.items()):
        for c in CLASSES:
            line(axes, table, f"a_prime_{c}", COLOUR[c], f"$a'_{c}$", sample, index)
    axes.axhline(0, color="0.6", linewidth=0.6, zorder=0)
    axes.set_ylabel(r"$a'_i$")
    return figure, axes


def network_figure(samples):
    figure, axes = plt.subplots(figsize=(4.8, 3.6))
    for index, (sample, table) in enumerate(samples.items()):
        for c in CLASSES:
            line(axes, table, f"k_{c}_strong", COLOUR[c], f"$k_{c}^S$", sample, index)
            line(axes, table, f"k_{c}_weak", COLOUR[c], f"$k_{c}^W$", sample, index, dashed=True)
    axes.set_ylabel(r"$k_i^S$ (full), $k_i^W$ (dashed)")
    axes.set_ylim(bottom=0)
    return figure, axes


DRAW = {"fig16": partial_stress_figure, "fig17": proportions_figure, "fig18": signed_anisotropy_figure,
        "fig21": network_figure}


def class_figure(figure_name, samples):
    figure, axes = DRAW[figure_name](samples)
    axes.set_xlabel(r"$\varepsilon_q$")
    axes.legend(fontsize=7, ncol=2)
    figure.tight_layout()
    return figure


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--sample", nargs=2, action="append", metavar=("NAME", "SNAPSHOTS_CSV"), required=True,
                        help="a sample's name (S1) and its snapshot table; repeatable")
    parser.add_argument("--figure", choices=sorted(FIGURES), required=True)
    add_figure_arguments(parser)
    args = parser.parse_args(argv)
    samples = {name: read_snapshots(path, args.figure) for name, path in args.sample}
    provenance = {name: provenance_of_csv(path).get("program", "") for name, path in args.sample}
    save_figure(class_figure(args.figure, samples), args.output, provenance, args.dpi)


def from_snakemake(rule):
    return sample_arguments(rule) + ["--figure", rule.params.figure] + figure_arguments(rule)


if __name__ == "__main__":
    run(main, from_snakemake, globals())
