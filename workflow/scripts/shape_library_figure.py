"""The shape library's distributions: vertex, face and facet counts, flat and sharp edges, elongation, flatness,
sphericity (the companion of the paper's figure 2)."""
import argparse
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from outputs import add_figure_arguments, figure_arguments, provenance_of_csv, run, save_figure  # noqa: E402
from shape_statistics import read_shapes  # noqa: E402


def count_histogram(axes, values, label, paper_range):
    edges = np.arange(values.min() - 0.5, values.max() + 1.5)
    axes.hist(values, bins=edges, color="0.55", edgecolor="0.25", linewidth=0.4)
    axes.axvline(values.mean(), color="C3", label=f"mean {values.mean():.1f}")
    for bound in paper_range:
        axes.axvline(bound, color="C0", linestyle=":", linewidth=0.8)
    axes.set_xlabel(label)
    axes.set_ylabel("shapes")
    axes.legend(fontsize=7)


def ratio_histogram(axes, values, label):
    axes.hist(values, bins=20, color="0.55", edgecolor="0.25", linewidth=0.4)
    axes.axvline(values.mean(), color="C3", label=f"mean {values.mean():.2f}")
    axes.set_xlabel(label)
    axes.set_ylabel("shapes")
    axes.legend(fontsize=7)


def library_figure(table):
    figure, axes = plt.subplots(3, 3, figsize=(10, 9))
    count_histogram(axes[0, 0], table["vertices"], "vertices per shape", (8, 37))
    count_histogram(axes[0, 1], table["faces"], "faces (triangles) per shape", (12, 70))
    count_histogram(axes[0, 2], table["facets"], "facets per shape (5° topology angle)", ())
    ratio_histogram(axes[1, 0], table["coplanar_edge_fraction"], "edges inside a facet, fraction")
    ratio_histogram(axes[1, 1], table["mean_dihedral_deg"], "dihedral angle between facets, mean (°)")
    ratio_histogram(axes[1, 2], table["sphericity"], "sphericity (Wadell)")
    ratio_histogram(axes[2, 0], table["elongation"], "elongation b/a")
    ratio_histogram(axes[2, 1], table["flatness"], "flatness c/b")
    axes[2, 2].scatter(table["elongation"], table["flatness"], s=4, color="0.3")
    axes[2, 2].set_xlabel("elongation b/a")
    axes[2, 2].set_ylabel("flatness c/b")
    figure.suptitle(f"Shape library: {len(table)} convex polyhedra (dotted: the paper's ranges)", fontsize=10)
    figure.tight_layout()
    return figure


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("shapes_csv", help="per-shape table written by `polyshear shapes --stats`")
    add_figure_arguments(parser)
    args = parser.parse_args(argv)
    table = read_shapes(args.shapes_csv)
    save_figure(library_figure(table), args.output, provenance_of_csv(args.shapes_csv), args.dpi)


def from_snakemake(rule):
    return [rule.input[0], *figure_arguments(rule)]


if __name__ == "__main__":
    run(main, from_snakemake, globals())
