"""Figure 8 of the paper from `polyshear analyze`'s connectivity tables: P(c), the
fraction of the (non-rattler) particles with c force-bearing contacts, at the last
snapshot of each sample (the critical state), as bars side by side per sample."""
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

COLUMNS = ["snapshot", "epsq", "c", "P"]
STYLE = {"S1": dict(color="C3", label="S1 (polyhedra)"), "S2": dict(color="C0", label="S2 (spheres)")}


def last_connectivity(path):
    """(eps_q, c, P) at the table's last snapshot; rows with no number are skipped."""
    table = read_table(path, COLUMNS, "connectivity")
    table = table[COLUMNS].apply(pd.to_numeric, errors="coerce").dropna(subset=["snapshot", "c"])
    if table.empty:
        raise SystemExit(f"error: {path}: the connectivity table is empty")
    last = table[table["snapshot"] == table["snapshot"].max()].sort_values("c")
    last = last[np.isfinite(last["P"])]
    return float(last["epsq"].iloc[0]) if len(last) else float("nan"), last["c"].to_numpy(int), last["P"].to_numpy()


def connectivity_figure(samples):
    figure, axes = plt.subplots(figsize=(4.5, 3.4))
    width = 0.8 / max(len(samples), 1)
    for k, (sample, (epsq, c, P)) in enumerate(samples.items()):
        style = dict(STYLE.get(sample, dict(label=sample)))
        style["label"] = rf"{style['label']}, $\varepsilon_q$ = {epsq:.3g}"
        axes.bar(c + (k - (len(samples) - 1) / 2) * width, P, width=width, edgecolor="k", linewidth=0.5, **style)
    everything = np.concatenate([c for _, c, _ in samples.values()] + [np.zeros(0, int)])
    if len(everything):
        axes.set_xticks(np.arange(everything.min(), everything.max() + 1))
    axes.set_xlabel(r"$c$")
    axes.set_ylabel(r"$P(c)$")
    axes.set_ylim(bottom=0)
    axes.legend(fontsize=8)
    figure.tight_layout()
    return figure


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--sample", nargs=2, action="append", metavar=("NAME", "CONNECTIVITY_CSV"), required=True,
                        help="a sample's name (S1, S2) and its connectivity table; repeatable")
    add_figure_arguments(parser)
    args = parser.parse_args(argv)
    samples = {name: last_connectivity(path) for name, path in args.sample}
    provenance = {name: provenance_of_csv(path).get("program", "") for name, path in args.sample}
    save_figure(connectivity_figure(samples), args.output, provenance, args.dpi)


def from_snakemake(rule):
    return sample_arguments(rule) + figure_arguments(rule)


if __name__ == "__main__":
    run(main, from_snakemake, globals())
