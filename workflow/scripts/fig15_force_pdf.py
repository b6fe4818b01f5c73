"""Figure 15 of the paper from `polyshear analyze`'s force-pdf and snapshot tables:
the pdf of the normalised radial force f = f_n/<f_n> at the last snapshot of each
sample, on log-linear axes (the table's linear bins) and on log-log axes (its log
bins). Empty bins are left out (a log axis cannot show them). Each panel also draws,
for each sample, the snapshot table's fits:

    P(f) = A exp(-beta f)   on f > 1 (the strong forces)
    P(f) = B f^alpha        on f < 1 (the weak forces)

with beta and alpha from the snapshot table and the prefactors A and B fitted here,
by least squares on ln P with the exponent held fixed, to the non-empty bins inside
the fit's range of the binning the exponent is measured on (`polyshear analyze`
fits beta on the linear bins, alpha on the log bins; the other binning stands in
where that one has no bin in the range). The same two curves are drawn on both
panels, each over the range of the data it was fitted to. A fit whose exponent is
not a number, or whose range holds no data, is not drawn."""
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

PDF = ["snapshot", "epsq", "bins", "f", "density"]
SNAPSHOT = ["snapshot", "epsq", "beta", "alpha"]
STYLE = {"S1": dict(color="C3", marker="o", label="S1 (polyhedra)"),
         "S2": dict(color="C0", marker="s", label="S2 (spheres)")}


def numeric_table(path, columns, what, numeric):
    table = read_table(path, columns, what)[columns].copy()
    for column in numeric:
        table[column] = pd.to_numeric(table[column], errors="coerce")
    table = table.dropna(subset=["snapshot"])
    if table.empty:
        raise SystemExit(f"error: {path}: the {what} table is empty")
    return table


def last_pdf(pdf_path, snapshots_path):
    """The pdf rows of the last snapshot, with finite positive f and density, and that
    snapshot's row of the snapshot table."""
    columns = PDF + (["class"] if "class" in read_table(pdf_path, PDF, "force pdf").columns else [])
    pdf = numeric_table(pdf_path, columns, "force pdf", ["snapshot", "epsq", "f", "density"])
    if "class" in pdf.columns:  # the per-class rows (fig20's) are not this figure's
        pdf = pdf[pdf["class"].astype(str) == "all"]
    snapshots = numeric_table(snapshots_path, SNAPSHOT, "snapshot", SNAPSHOT)
    index = pdf["snapshot"].max()
    rows = pdf[pdf["snapshot"] == index]
    rows = rows[np.isfinite(rows["f"]) & np.isfinite(rows["density"]) & (rows["f"] > 0) & (rows["density"] > 0)]
    row = snapshots[snapshots["snapshot"] == index]
    if row.empty:
        raise SystemExit(f"error: {snapshots_path}: no snapshot {int(index)} (the last of {pdf_path})")
    return rows, row.iloc[0]


def prefactor(f, density, law):
    """The least-squares prefactor on ln density of the law (a function of f, prefactor 1)."""
    f, density = np.asarray(f, float), np.asarray(density, float)
    keep = (density > 0) & np.isfinite(law(f)) & (law(f) > 0)
    if not keep.any():
        return float("nan")
    return float(np.exp(np.mean(np.log(density[keep]) - np.log(law(f[keep])))))


def in_range(rows, inside, preferred):
    """(f, density) of the rows inside the range, from the preferred binning if it has any."""
    for bins in (preferred, "log" if preferred == "linear" else "linear"):
        chosen = rows[(rows["bins"] == bins) & inside(rows["f"])]
        if len(chosen):
            return chosen["f"].to_numpy(float), chosen["density"].to_numpy(float)
    return np.zeros(0), np.zeros(0)


def fits(rows, row):
    """[(label, f grid, P on it)] of the tail and the weak-force law, where they can be drawn."""
    drawn = []
    beta, alpha = float(row["beta"]), float(row["alpha"])
    f, density = in_range(rows, lambda x: x > 1, "linear")
    if np.isfinite(beta) and len(f):
        law = lambda x: np.exp(-beta * x)  # noqa: E731
        A = prefactor(f, density, law)
        grid = np.linspace(1, f.max(), 100)
        if np.isfinite(A):
            drawn.append((rf"$e^{{-\beta f}}$, $\beta$ = {beta:.3g}", grid, A * law(grid)))
    f, density = in_range(rows, lambda x: x < 1, "log")
    if np.isfinite(alpha) and len(f):
        law = lambda x: x ** alpha  # noqa: E731
        B = prefactor(f, density, law)
        grid = np.geomspace(f.min(), 1, 100)
        if np.isfinite(B):
            drawn.append((rf"$f^{{\alpha}}$, $\alpha$ = {alpha:.3g}", grid, B * law(grid)))
    return drawn


def pdf_figure(samples):
    figure, (linear, logarithmic) = plt.subplots(1, 2, figsize=(8.4, 3.5))
    for sample, (rows, row) in samples.items():
        style = dict(STYLE.get(sample, dict(marker="^", label=sample)))
        label, marker = style.pop("label"), style.pop("marker")
        label = rf"{label}, $\varepsilon_q$ = {row['epsq']:.3g}"
        drawn = fits(rows, row)
        for axes, bins in ((linear, "linear"), (logarithmic, "log")):
            data = rows[rows["bins"] == bins].sort_values("f")
            axes.plot(data["f"], data["density"], linestyle="none", marker=marker, markersize=3, label=label, **style)
            for (fit_label, grid, values), dash in zip(drawn, ("--", ":")):
                axes.plot(grid, values, linestyle=dash, linewidth=1.2, label=f"{sample} {fit_label}", **style)
    linear.set_yscale("log")
    logarithmic.set_xscale("log")
    logarithmic.set_yscale("log")
    densities = np.concatenate([rows["density"].to_numpy(float) for rows, _ in samples.values()] + [np.zeros(0)])
    for axes in (linear, logarithmic):
        if len(densities):  # the data set the scale, not a fit extrapolated to f -> 0
            axes.set_ylim(densities.min() / 3, densities.max() * 3)
        axes.axvline(1, color="0.7", linewidth=0.6, zorder=0)
        axes.set_xlabel(r"$f_n/\langle f_n\rangle$")
        axes.set_ylabel(r"$P(f_n/\langle f_n\rangle)$")
        axes.legend(fontsize=6)
    figure.tight_layout()
    return figure


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--sample", nargs=3, action="append", metavar=("NAME", "FORCE_PDF_CSV", "SNAPSHOTS_CSV"),
                        required=True,
                        help="a sample's name (S1, S2), its force-pdf and its snapshot table; repeatable")
    add_figure_arguments(parser)
    args = parser.parse_args(argv)
    samples = {name: last_pdf(pdf, snapshots) for name, pdf, snapshots in args.sample}
    provenance = {name: {"force_pdf": provenance_of_csv(pdf).get("program", ""),
                         "snapshots": provenance_of_csv(snapshots).get("program", "")}
                  for name, pdf, snapshots in args.sample}
    save_figure(pdf_figure(samples), args.output, provenance, args.dpi)


def from_snakemake(rule):
    return sample_arguments(rule, "force_pdf", "snapshots") + figure_arguments(rule)


if __name__ == "__main__":
    run(main, from_snakemake, globals())
