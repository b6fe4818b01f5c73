"""Figure 11 of the paper from `polyshear analyze`'s angular and snapshot tables:
polar plots of P(theta), <f_n>(theta), <f_t>(theta) and <l>(theta) at the last
snapshot of each sample (the residual state), theta the angle of the branch vector
with the compression axis, drawn vertical. The binned data (theta in [0, pi]) are
mirrored onto the full circle (theta -> -theta, the axisymmetric cut); empty bins
are left out. The curves are the harmonic fits with the snapshot table's
anisotropies a_fit, a_n_fit, a_t_fit, a_l_fit:

    P(theta)     = (1/4pi) [1 + a   (3 cos^2 theta - 1)]
    <f_n>(theta) = f0      [1 + a_n (3 cos^2 theta - 1)]
    <f_t>(theta) = f0 a_t sin 2theta
    <l>(theta)   = l0      [1 + a_l (3 cos^2 theta - 1)]

where f0 and l0 are the averages of the binned <f_n> and <l> weighted by P times the
bin's solid angle; the bins are of equal solid angle (equal widths in cos theta), so
the weight is P and f0 = <f_n>, l0 = <l> over all contacts. <f_t> changes sign with
sin 2theta, so its panel draws |<f_t>| and |f0 a_t sin 2theta| (a radius cannot be
negative): four lobes at pi/4 from the axis."""
import argparse
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from outputs import (add_figure_arguments, figure_arguments, provenance_of_csv, read_table, run,  # noqa: E402
                     sample_arguments, save_figure)

ANGULAR = ["snapshot", "epsq", "theta", "P", "mean_length", "mean_fn", "mean_ft"]
SNAPSHOT = ["snapshot", "epsq", "a_fit", "a_n_fit", "a_t_fit", "a_l_fit"]
STYLE = {"S1": dict(color="C3", marker="o", label="S1 (polyhedra)"),
         "S2": dict(color="C0", marker="s", label="S2 (spheres)")}
PANELS = [("P", r"$P_\Omega(\theta)$"), ("mean_fn", r"$\langle f_n\rangle(\theta)$"),
          ("mean_ft", r"$|\langle f_t\rangle(\theta)|$"), ("mean_length", r"$\langle \ell\rangle(\theta)$")]


def numeric_table(path, columns, what):
    table = read_table(path, columns, what)[columns].apply(pd.to_numeric, errors="coerce")
    table = table.dropna(subset=["snapshot"])
    if table.empty:
        raise SystemExit(f"error: {path}: the {what} table is empty")
    return table


def last_snapshot(angular_path, snapshots_path):
    """The angular bins of the last snapshot and that snapshot's row of the snapshot table."""
    angular = numeric_table(angular_path, ANGULAR, "angular")
    snapshots = numeric_table(snapshots_path, SNAPSHOT, "snapshot")
    index = angular["snapshot"].max()
    bins = angular[angular["snapshot"] == index].sort_values("theta")
    row = snapshots[snapshots["snapshot"] == index]
    if row.empty:
        raise SystemExit(f"error: {snapshots_path}: no snapshot {int(index)} (the last of {angular_path})")
    return bins, row.iloc[0]


def weighted_mean(values, P):
    """The mean of the finite values weighted by P (the bins are of equal solid angle)."""
    values, P = np.asarray(values, float), np.asarray(P, float)
    keep = np.isfinite(values) & np.isfinite(P) & (P > 0)
    return float(np.sum(values[keep] * P[keep]) / np.sum(P[keep])) if keep.any() else float("nan")


def harmonic_fits(bins, row, theta):
    """The four fitted functions on the angles theta, from the snapshot row's anisotropies."""
    f0 = weighted_mean(bins["mean_fn"], bins["P"])
    l0 = weighted_mean(bins["mean_length"], bins["P"])
    shape = 3 * np.cos(theta) ** 2 - 1
    return {
        "P": (1 + row["a_fit"] * shape) / (4 * np.pi),
        "mean_fn": f0 * (1 + row["a_n_fit"] * shape),
        "mean_ft": np.abs(f0 * row["a_t_fit"] * np.sin(2 * theta)),
        "mean_length": l0 * (1 + row["a_l_fit"] * shape),
    }


def polar_figure(samples):
    figure, grid = plt.subplots(2, 2, figsize=(6.4, 6.6), subplot_kw=dict(projection="polar"))
    theta = np.linspace(0, 2 * np.pi, 361)
    for axes, (column, title) in zip(grid.flat, PANELS):
        axes.set_theta_zero_location("N")  # the compression axis is vertical
        axes.set_theta_direction(-1)
        top = 0.0
        for sample, (bins, row) in samples.items():
            style = dict(STYLE.get(sample, dict(marker="^", label=sample)))
            label, marker = style.pop("label"), style.pop("marker")
            values = bins[column].to_numpy(float)
            if column == "mean_ft":
                values = np.abs(values)
            angle = bins["theta"].to_numpy(float)
            keep = np.isfinite(values) & np.isfinite(angle) & np.isfinite(bins["P"].to_numpy(float))
            keep &= bins["P"].to_numpy(float) > 0
            angle, values = angle[keep], values[keep]
            axes.plot(np.concatenate([angle, 2 * np.pi - angle]), np.concatenate([values, values]),
                      linestyle="none", marker=marker, markersize=2.5, label=f"{label}", **style)
            fit = harmonic_fits(bins, row, theta)[column]
            if np.isfinite(fit).all():
                axes.plot(theta, fit, linewidth=1.1, label=f"{label} fit", **style)
                top = max(top, float(np.max(fit)))
            if len(values):
                top = max(top, float(np.max(values)))
        axes.set_rlim(0, 1.1 * top if top > 0 else 1)
        axes.yaxis.set_major_locator(MaxNLocator(3, prune="lower"))
        axes.set_title(title, fontsize=10, pad=12)
        axes.tick_params(labelsize=6)
        # the radii written by hand, over the data, where matplotlib would draw them under it
        axes.set_yticklabels([])
        for radius in axes.get_yticks():
            if 0 < radius <= axes.get_rmax():
                axes.text(np.radians(67.5), radius, f"{radius:g}", fontsize=6, ha="left", va="bottom", zorder=10,
                          bbox=dict(facecolor="white", alpha=0.75, edgecolor="none", pad=0.5))
    states = ", ".join(rf"{sample} $\varepsilon_q$ = {row['epsq']:.3g}" for sample, (_, row) in samples.items())
    handles, labels = grid.flat[0].get_legend_handles_labels()
    figure.legend(handles, labels, loc="lower center", ncol=max(2, len(labels)), fontsize=7, title=states,
                  title_fontsize=7, frameon=False)
    figure.tight_layout(rect=(0, 0.07, 1, 1))
    return figure


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--sample", nargs=3, action="append", metavar=("NAME", "ANGULAR_CSV", "SNAPSHOTS_CSV"),
                        required=True, help="a sample's name (S1, S2), its angular and its snapshot table; repeatable")
    add_figure_arguments(parser)
    args = parser.parse_args(argv)
    samples = {name: last_snapshot(angular, snapshots) for name, angular, snapshots in args.sample}
    provenance = {name: {"angular": provenance_of_csv(angular).get("program", ""),
                         "snapshots": provenance_of_csv(snapshots).get("program", "")}
                  for name, angular, snapshots in args.sample}
    save_figure(polar_figure(samples), args.output, provenance, args.dpi)


def from_snakemake(rule):
    return sample_arguments(rule, "angular", "snapshots") + figure_arguments(rule)


if __name__ == "__main__":
    run(main, from_snakemake, globals())
