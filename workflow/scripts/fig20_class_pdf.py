"""Figure 20 of the paper from `polyshear analyze`'s force-pdf table: the pdf of the
radial force f = f_n/<f_n> at the simple (s), double (d) and triple (t) contacts, at
the last snapshot, on log-linear axes (the table's linear bins, panel a) and log-log
axes (its log bins, panel b). <f_n> is the mean over all classes, so the classes
share one force scale; each class's pdf is normalised over its own contacts. The
pdf of all contacts is drawn in grey for reference. Empty bins are left out."""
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

PDF = ["snapshot", "epsq", "class", "bins", "f", "density"]
STYLE = {"s": dict(color="C3", marker="o", label="simple (s)"), "d": dict(color="C2", marker="s", label="double (d)"),
         "t": dict(color="C0", marker="^", label="triple (t)"),
         "all": dict(color="0.6", marker="", label="all", linewidth=1)}
FILL = {"S1": True, "S2": False}


def last_snapshot(path):
    """The rows of the last snapshot with finite, positive f and density."""
    table = read_table(path, PDF, "force pdf")[PDF].copy()
    for column in ("snapshot", "epsq", "f", "density"):
        table[column] = pd.to_numeric(table[column], errors="coerce")
    table["class"] = table["class"].astype(str)
    table = table.dropna(subset=["snapshot"])
    if table.empty:
        raise SystemExit(f"error: {path}: the force pdf table is empty")
    rows = table[table["snapshot"] == table["snapshot"].max()]
    keep = np.isfinite(rows["f"]) & np.isfinite(rows["density"]) & (rows["f"] > 0) & (rows["density"] > 0)
    return rows[keep]


def class_pdf_figure(samples):
    figure, (linear, logarithmic) = plt.subplots(1, 2, figsize=(8.4, 3.5))
    for index, (sample, rows) in enumerate(samples.items()):
        epsq = rows["epsq"].iloc[0] if len(rows) else float("nan")
        for name in ("all", "s", "d", "t"):
            style = dict(STYLE[name])
            label = style.pop("label")
            label = f"{label}" if len(samples) == 1 else f"{sample} {label}"
            if name == "s":
                label += rf", $\varepsilon_q$ = {epsq:.3g}"
            colour = style.pop("color")
            marker = style.pop("marker")
            width = style.pop("linewidth", 0.8)
            for axes, bins in ((linear, "linear"), (logarithmic, "log")):
                data = rows[(rows["class"] == name) & (rows["bins"] == bins)].sort_values("f")
                if data.empty:
                    continue
                axes.plot(data["f"], data["density"], color=colour, marker=marker, markersize=3, linewidth=width,
                          markerfacecolor=colour if index == 0 else "none", label=label)
    linear.set_yscale("log")
    logarithmic.set_xscale("log")
    logarithmic.set_yscale("log")
    for axes, tag in ((linear, "(a)"), (logarithmic, "(b)")):
        axes.axvline(1, color="0.8", linewidth=0.6, zorder=0)
        axes.set_xlabel(r"$f_n/\langle f_n\rangle$")
        axes.set_ylabel(r"$P(f_n/\langle f_n\rangle)$")
        axes.set_title(tag, fontsize=8, loc="left")
        if axes.get_legend_handles_labels()[0]:
            axes.legend(fontsize=6)
    figure.tight_layout()
    return figure


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--sample", nargs=2, action="append", metavar=("NAME", "FORCE_PDF_CSV"), required=True,
                        help="a sample's name (S1) and its force-pdf table; repeatable")
    add_figure_arguments(parser)
    args = parser.parse_args(argv)
    samples = {name: last_snapshot(path) for name, path in args.sample}
    provenance = {name: provenance_of_csv(path).get("program", "") for name, path in args.sample}
    save_figure(class_pdf_figure(samples), args.output, provenance, args.dpi)


def from_snakemake(rule):
    return sample_arguments(rule) + figure_arguments(rule)


if __name__ == "__main__":
    run(main, from_snakemake, globals())
