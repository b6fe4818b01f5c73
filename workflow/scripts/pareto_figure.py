"""The trade study's Pareto figure: cost (wall s of compression + shear) against the
error of the critical-state q/p, one panel per sample, one curve per knob through its
values (each value's mean cost over its seeds and the size of its effect paired by
seed, with the 95 % interval as an error bar where it ran on two seeds or more, in the
order of the values), the default settings they vary and the presets marked, and the
reference's spread over seeds shaded (errors below it cannot be told from seed
noise). Inputs: the run table and the knob effects of tradeoff_table.py. Runs that did
not finish (finished = no) are left out; each panel's title counts them, and a sample
none of whose runs finished gets a panel that says so."""
import argparse
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from outputs import (add_figure_arguments, figure_arguments, provenance_of_csv, read_table, run,  # noqa: E402
                     save_figure)

ERROR = "critical_q_over_p_error"
NOISE = "critical_q_over_p_noise"
EFFECT = "critical_q_over_p_effect"
CI = "critical_q_over_p_ci"
COLUMNS = ["sample", "knob", "value", "seed", "finished", "wall_s", ERROR, NOISE]
EFFECT_COLUMNS = ["sample", "knob", "value", "wall_s", EFFECT, CI]
SPECIAL = ("reference", "default", "preset")


def knob_curve(effects):
    """(values, mean cost, |effect|, ci) of one knob's effect rows, in the order of the
    values; ci is NaN where a value ran on fewer than two seeds."""
    effects = effects.iloc[np.argsort(effects["value"].astype(float).to_numpy())]
    return (list(effects["value"]), effects["wall_s"].to_numpy(), effects[EFFECT].abs().to_numpy(),
            effects[CI].to_numpy(dtype=float))


def bars(size, ci):
    """errorbar's bars about |effect| = size: the interval, cut at 0 below (a size is not
    negative); none where no value has an interval."""
    size, ci = np.atleast_1d(np.asarray(size, dtype=float)), np.atleast_1d(np.asarray(ci, dtype=float))
    return np.vstack([np.minimum(ci, size), ci]) if np.isfinite(ci).any() else None


def finished_rows(table):
    """The rows of the runs that finished."""
    return table[table["finished"].astype(str) == "yes"]


def sample_panel(axes, sample, rows, effects, colors, unfinished=0):
    """colors: {knob: colour}, the same in every panel; rows: the sample's finished runs;
    effects: its knob effects with an effect; unfinished: how many of its runs did not
    finish."""
    left_out = f"; {unfinished} run{'s' if unfinished != 1 else ''} did not finish, not drawn" if unfinished else ""
    if rows.empty or rows[ERROR].isna().all():
        why = "no run finished" if rows.empty else "no errors (fewer than 2 reference runs finished)"
        axes.text(0.5, 0.5, why, ha="center", va="center", transform=axes.transAxes)
        axes.set_title(f"{sample}{left_out}", fontsize=9)
        return
    noise = float(rows[NOISE].iloc[0])
    axes.axhspan(0, noise, color="0.9", label="reference spread over seeds")
    for knob, knob_effects in effects[~effects["knob"].isin(SPECIAL)].groupby("knob"):
        values, cost, error, ci = knob_curve(knob_effects)
        axes.errorbar(cost, error, yerr=bars(error, ci), marker="o", markersize=3, linewidth=1, elinewidth=0.6,
                      capsize=1.5, color=colors[knob], label=knob)
        for value, x, y in zip(values, cost, error):
            axes.annotate(f"{float(value):g}", (x, y), fontsize=5, xytext=(2, 2), textcoords="offset points")
    default = effects[effects["knob"] == "default"]
    size = default[EFFECT].abs()
    axes.errorbar(default["wall_s"], size, yerr=bars(size, default[CI]), fmt="D", color="k", markersize=4,
                  capsize=1.5, zorder=3, label="default (the knobs' centre)")
    reference = rows[rows["knob"] == "reference"]
    axes.scatter(reference["wall_s"], reference[ERROR].abs(), marker="s", color="k", s=14, label="reference seeds")
    for _, preset in effects[effects["knob"] == "preset"].iterrows():
        size = abs(preset[EFFECT])
        axes.errorbar(preset["wall_s"], size, yerr=bars(size, preset[CI]), fmt="*", markersize=10, color="gold",
                      markeredgecolor="k", markeredgewidth=0.5, ecolor="k", capsize=1.5, zorder=3)
        axes.annotate(preset["value"], (preset["wall_s"], abs(preset[EFFECT])), fontsize=6, xytext=(4, -8),
                      textcoords="offset points")
    axes.set_xscale("log")
    axes.set_xlabel("cost: wall s of compression + shear")
    axes.set_ylabel(r"|error| of critical-state $q/p$ (bars: 95 % interval)")
    axes.set_title(f"{sample} (stars: presets){left_out}", fontsize=9)
    axes.legend(fontsize=6)


def pareto_figure(table, effects):
    samples = sorted(table["sample"].unique())
    knobs = sorted(set(table["knob"]) - set(SPECIAL))
    colors = {knob: f"C{index}" for index, knob in enumerate(knobs)}
    figure, panels = plt.subplots(1, len(samples), figsize=(4.8 * len(samples), 3.8), squeeze=False)
    finished = finished_rows(table)
    measured = effects[effects[EFFECT].notna()]
    for axes, sample in zip(panels[0], samples):
        mine = table["sample"] == sample
        sample_panel(axes, sample, finished[finished["sample"] == sample], measured[measured["sample"] == sample],
                     colors, unfinished=int(mine.sum()) - int((finished["sample"] == sample).sum()))
    figure.tight_layout()
    return figure


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("table", help="tradeoff.csv, the run table of tradeoff_table.py")
    parser.add_argument("effects", help="effects.csv, the knob effects of tradeoff_table.py")
    add_figure_arguments(parser)
    args = parser.parse_args(argv)
    table = read_table(args.table, COLUMNS, "trade study")
    effects = read_table(args.effects, EFFECT_COLUMNS, "knob effects")
    for frame in (table, effects):
        frame["value"] = frame["value"].fillna("").astype(str)
    if table.empty:
        raise SystemExit(f"error: {args.table}: the trade-study table is empty")
    save_figure(pareto_figure(table, effects), args.output, provenance_of_csv(args.table), args.dpi)


def from_snakemake(rule):
    return [rule.input[0], rule.input[1], *figure_arguments(rule)]


if __name__ == "__main__":
    run(main, from_snakemake, globals())
