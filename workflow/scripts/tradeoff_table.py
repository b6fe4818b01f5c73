"""The speed/accuracy trade study's table (docs/tradeoff.md): one row per run, its cost and
its metrics, and each metric's error against the mean of the reference runs.

Inputs, per run (`--run SAMPLE KNOB VALUE SEED STATUS SERIES SNAPSHOTS SHEAR_H5
COMPRESS_H5 COMPRESS_TSV SHEAR_TSV`, repeatable): the run's status (the last stage's
status file of tradeoff_stage.py, or `-` for a run known to have finished), the series
table of `polyshear export --series`, the snapshot table of `polyshear analyze`, the
shear file (its last snapshot's contact gaps and particle sizes), the compressed
packing (/stage@steps) and the Snakemake benchmarks of the compression and of the
shear. KNOB `reference` marks the reference runs (one per seed, at least two per
sample); every other row is measured against the mean of its sample's finished
reference rows.

A run whose status says it did not finish is a row with finished = no, its reason
(the stage, the program's exit status, the last line of its log) and empty cost,
metrics and errors; its files are not read. It takes no part in the reference mean
and spread; where fewer than two of a sample's reference runs finished, that sample's
errors are left empty (and the Markdown says so) rather than the table not written.

A second table, the knob effects, has one row per knob value (the default and each
preset included): its mean cost and, for the headline metrics, the effect of the knob
against the reference paired by seed, with its confidence interval and whether it is
resolved. The Markdown opens with the answer to "to get q/p within X of the converged
answer, what do I run, at what cost" drawn from those intervals.

Definitions: DEFINITIONS below (also written into the Markdown table)."""
import argparse
import csv
import io
import math
import sys
from pathlib import Path

import numpy as np
import pandas as pd
from scipy import stats

sys.path.insert(0, str(Path(__file__).resolve().parent))
from outputs import (csv_comment, open_polyshear_h5, provenance_of_csv, provenance_of_h5, run,  # noqa: E402
                     snapshot_index, write_text)
from reproduction_table import DEFAULT_CRITICAL_FRACTION, critical_state, read_numeric  # noqa: E402
from tradeoff_stage import read_status  # noqa: E402

SERIES = ["step", "epsq", "epsp", "p", "q_over_p", "z", "sweeps", "sxx", "syy", "szz", "wall_sxx", "wall_syy",
          "wall_szz"]
SNAPSHOTS = ["snapshot", "a", "a_n", "a_t"]
REFERENCE = "reference"
# a constant, not the docstring: under Snakemake's script directive the module has none
DEFINITIONS = """\
  cost            wall_s: wall seconds of compression + shear (the benchmarks' `s`);
                  shear_s_per_strain: the shear's wall seconds over its last eps_q (one
                  thread per run, so also its CPU seconds per unit strain);
                  particle_steps_per_s: particles x (compression + shear steps) / wall_s;
                  median_sweeps: the median NLGS sweeps per step of the shear series.
  critical state  the series rows whose eps_q >= F * the run's largest eps_q
                  (F = --critical-fraction, default 0.75).
  peak_q_over_p   the largest q/p of the series; critical_q_over_p its mean over the
                  critical state; z_end, epsp_end: the last series row.
  a, a_n, a_t     the last snapshot's row of the snapshot table.
  overlaps        overlap = max(0, -gap) at every contact point of the last snapshot
                  (walls included), over the mean particle diameter of that snapshot:
                  mean_overlap_over_d (mean over the points), max_overlap_over_d.
  stress_mismatch the mean over the critical state of max_i |s_ii - wall_s_ii| / p:
                  how far the internal stress is from the walls' (i = x, y, z).
  finished        yes when every stage of the run (compress, shear, export, analyze)
                  exited 0; no: `reason` names the first stage that did not, its
                  exit status and the last line of its log, and the row's cost,
                  metrics and errors are empty.
  error           metric - the mean of the sample's finished reference runs; noise: the
                  sample standard deviation of the metric over the reference runs;
                  below_noise: |error| <= noise (the error cannot be told from the
                  spread over seeds).
  effect          (the effects table) for a knob value run on seeds i = 1..n that the
                  reference also finished on: d_i = metric_i - reference metric_i, the
                  effect is mean(d) and ci the half-width of its 95 % Student interval,
                  t(0.975, n - 1) sd(d) / sqrt(n): pairing by seed takes out the part of
                  the packing-to-packing scatter both runs share. No ci below n = 2.
  resolved        yes when the interval excludes 0 (|effect| > ci) and |effect| exceeds
                  the reference's own spread over seeds (noise); no otherwise; empty
                  below n = 2.
  within X        (the answer) the cheapest knob value, default or preset (by mean
                  wall_s) whose |critical_q_over_p effect| + ci <= X: within X of the
                  reference at 95 % confidence."""
# the metrics, in table order (DEFINITIONS says what each is)
METRICS = ["peak_q_over_p", "critical_q_over_p", "z_end", "epsp_end", "a", "a_n", "a_t", "mean_overlap_over_d",
           "max_overlap_over_d", "stress_mismatch"]
COST = ["wall_s", "compress_s", "shear_s", "shear_s_per_strain", "particles", "particle_steps_per_s", "median_sweeps"]
# the metrics whose knob effects get confidence intervals, and the answer's q/p bounds
EFFECT_METRICS = ["critical_q_over_p", "peak_q_over_p", "epsp_end", "z_end"]
CONFIDENCE = 0.95
WITHIN = (0.005, 0.01, 0.02, 0.05)


# ---------------------------------------------------------------------------- reading

def read_wall_seconds(path):
    """The wall seconds of a Snakemake benchmark file (its first row's `s`)."""
    if not Path(path).is_file():
        raise SystemExit(f"error: {path}: no such file")
    table = pd.read_csv(path, sep="\t")
    if "s" not in table.columns or table.empty:
        raise SystemExit(f"error: {path}: not a Snakemake benchmark (no 's' column or no row)")
    return float(table["s"].iloc[0])


def read_compress_steps(path):
    with open_polyshear_h5(path, "packing") as handle:
        stage = handle.get("stage")
        if stage is None or "steps" not in stage.attrs:
            raise SystemExit(f"error: {path}: no /stage@steps")
        return int(stage.attrs["steps"])


def read_last_snapshot(path):
    """The contact gaps (m) and particle diameters (m) of a shear file's last snapshot."""
    with open_polyshear_h5(path, "shear") as handle:
        index = snapshot_index(handle, path)
        state = handle[f"snapshots/{index:03d}"]
        try:
            return state["contacts/gap"][:], state["particles/diameter"][:]
        except KeyError as error:
            raise SystemExit(f"error: {path}: snapshot {index:03d} lacks a dataset ({error})")


# ---------------------------------------------------------------------------- measures

def stress_mismatch(rows):
    """The mean over rows of max_i |s_ii - wall_s_ii| / p."""
    gaps = [np.abs(rows[axis] - rows[f"wall_{axis}"]) for axis in ("sxx", "syy", "szz")]
    return float((np.max(gaps, axis=0) / rows["p"]).mean())


def overlaps(gaps, diameters):
    """(mean, largest) overlap over the mean diameter; 0 without contact points."""
    overlap = np.clip(-np.asarray(gaps, dtype=float), 0, None) / float(np.mean(diameters))
    return (float(overlap.mean()), float(overlap.max())) if overlap.size else (0.0, 0.0)


def measure_run(series, snapshots, gaps, diameters, fraction):
    """Every metric of one run."""
    late = critical_state(series, fraction)
    last, snapshot = series.iloc[-1], snapshots.iloc[-1]
    mean_overlap, max_overlap = overlaps(gaps, diameters)
    return dict(peak_q_over_p=float(series["q_over_p"].max()), critical_q_over_p=float(late["q_over_p"].mean()),
                z_end=float(last["z"]), epsp_end=float(last["epsp"]), a=float(snapshot["a"]),
                a_n=float(snapshot["a_n"]), a_t=float(snapshot["a_t"]), mean_overlap_over_d=mean_overlap,
                max_overlap_over_d=max_overlap, stress_mismatch=stress_mismatch(late))


def measure_cost(compress_s, shear_s, particles, compress_steps, series):
    wall_s = compress_s + shear_s
    steps = compress_steps + int(series["step"].iloc[-1])
    strain = float(series["epsq"].iloc[-1])
    return dict(wall_s=wall_s, compress_s=compress_s, shear_s=shear_s,
                shear_s_per_strain=shear_s / strain if strain > 0 else float("nan"), particles=particles,
                particle_steps_per_s=particles * steps / wall_s if wall_s > 0 else float("nan"),
                median_sweeps=float(series["sweeps"].median()))


def unfinished_row(sample, knob, value, seed, status):
    """The row of a run that did not finish: who, why, and nothing measured."""
    reason = f"{status['stage']}: exit status {status.get('exit_status', '?')}: {status.get('reason', '')}"
    return dict(sample=sample, knob=knob, value=value, seed=seed, finished=False, reason=reason,
                **{name: None for name in COST + METRICS})


def add_errors(rows):
    """Each finished row's error of each metric against its sample's reference mean
    (over the finished reference runs), the reference's spread over seeds and whether
    the error lies within it. Returns {sample: why its errors are empty} for the
    samples with fewer than two finished reference runs."""
    empty = {}
    for sample in sorted({row["sample"] for row in rows}):
        references = [row for row in rows if row["sample"] == sample and row["knob"] == REFERENCE]
        if len(references) < 2:
            raise SystemExit(f"error: sample {sample}: {len(references)} reference run(s); at least 2 (seeds) "
                             "are needed to tell an error from the spread over seeds")
        finished = [row for row in references if row["finished"]]
        if len(finished) < 2:
            empty[sample] = (f"{len(finished)} of its {len(references)} reference runs finished; at least 2 are "
                             "needed for the errors")
        for metric in METRICS:
            if sample not in empty:
                values = np.array([row[metric] for row in finished])
                mean, noise = float(values.mean()), float(values.std(ddof=1))
            for row in rows:
                if row["sample"] != sample:
                    continue
                if sample in empty or not row["finished"]:
                    row.update({f"{metric}_error": None, f"{metric}_noise": None, f"{metric}_below_noise": None})
                    continue
                row[f"{metric}_error"] = row[metric] - mean
                row[f"{metric}_noise"] = noise
                row[f"{metric}_below_noise"] = bool(abs(row[metric] - mean) <= noise)
    return empty


# ---------------------------------------------------------------------------- knob effects

def paired_effect(differences, noise):
    """(effect, ci, resolved) of the differences knob - reference on shared seeds
    (DEFINITIONS: effect, resolved); ci and resolved are None below two seeds."""
    differences = np.asarray(differences, dtype=float)
    if differences.size == 0:
        return None, None, None
    effect = float(differences.mean())
    if differences.size < 2:
        return effect, None, None
    quantile = stats.t.ppf(0.5 + CONFIDENCE / 2, differences.size - 1)
    ci = float(quantile * differences.std(ddof=1) / math.sqrt(differences.size))
    return effect, ci, bool(abs(effect) > ci and abs(effect) > noise)


def mean_of(rows, name):
    values = [row[name] for row in rows]
    return float(np.mean(values)) if values else None


def knob_effects(rows, empty_errors):
    """One row per (sample, knob, value) but the reference: its runs, its mean cost and
    each EFFECT_METRICS' paired effect against the reference; empty effects for the
    samples of empty_errors (add_errors: too few finished references)."""
    references, groups = {}, {}
    for row in rows:
        if row["knob"] == REFERENCE:
            if row["finished"]:
                references.setdefault(row["sample"], {})[str(row["seed"])] = row
        else:
            groups.setdefault((row["sample"], row["knob"], str(row["value"])), []).append(row)
    effects = []
    for (sample, knob, value), members in groups.items():
        by_seed = {} if sample in empty_errors else references.get(sample, {})
        finished = [row for row in members if row["finished"]]
        paired = [row for row in finished if str(row["seed"]) in by_seed]
        effect = dict(sample=sample, knob=knob, value=value, runs=len(members), finished=len(finished),
                      seeds=len(paired), **{name: mean_of(finished, name) for name in
                                            ("wall_s", "shear_s_per_strain", "median_sweeps")})
        for metric in EFFECT_METRICS:
            differences = [row[metric] - by_seed[str(row["seed"])][metric] for row in paired]
            noise = paired[0][f"{metric}_noise"] if paired else None
            effect.update(zip((f"{metric}_effect", f"{metric}_ci", f"{metric}_resolved"),
                              paired_effect(differences, noise)))
        effects.append(effect)
    return effects


def setting_name(effect):
    if effect["knob"] in ("default", "preset"):
        return effect["value"] if effect["knob"] == "preset" else "default"
    return f"{effect['knob']} = {effect['value']}"


def answer(effects, within=WITHIN):
    """[(sample, X, the cheapest effect row within X at 95 % confidence or None)]."""
    metric = "critical_q_over_p"
    rows = []
    for sample in sorted({effect["sample"] for effect in effects}):
        bounded = [effect for effect in effects if effect["sample"] == sample and effect[f"{metric}_ci"] is not None]
        for bound in within:
            inside = [effect for effect in bounded
                      if abs(effect[f"{metric}_effect"]) + effect[f"{metric}_ci"] <= bound]
            rows.append((sample, bound, min(inside, key=lambda effect: effect["wall_s"]) if inside else None))
    return rows


def effect_columns():
    names = ["sample", "knob", "value", "runs", "finished", "seeds", "wall_s", "shear_s_per_strain", "median_sweeps"]
    return names + [f"{metric}_{part}" for metric in EFFECT_METRICS for part in ("effect", "ci", "resolved")]


# ---------------------------------------------------------------------------- the table

def columns():
    names = ["sample", "knob", "value", "seed", "finished", "reason"] + COST
    for metric in METRICS:
        names += [metric, f"{metric}_error", f"{metric}_noise", f"{metric}_below_noise"]
    return names


def cell(value):
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return ""
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return f"{value:.10g}"
    return str(value)


def to_csv(rows, names, provenance):
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(names)
    for row in rows:
        writer.writerow([cell(row[name]) for name in names])
    return csv_comment(provenance) + buffer.getvalue()


def answer_markdown(effects):
    """The answer table: for each sample and bound, the cheapest setting within it."""
    defaults = {effect["sample"]: effect["wall_s"] for effect in effects if effect["knob"] == "default"}
    lines = ["## To get the critical-state q/p within X of the converged answer", "",
             "The cheapest setting measured whose critical-state q/p lies within X of the reference's at 95 % "
             "confidence (|effect| + ci <= X, the effects table below); cost as the mean wall seconds of "
             "compression + shear, one thread, and against the default's.", "",
             "| sample | X | use | its effect ± ci | wall s | × default |", "|---|---:|---|---|---:|---:|"]
    for sample, bound, best in answer(effects):
        if best is None:
            lines.append(f"| {sample} | {bound:g} | no setting measured (run the reference's settings) | | | |")
            continue
        ratio = best["wall_s"] / defaults[sample] if defaults.get(sample) else float("nan")
        lines.append(f"| {sample} | {bound:g} | {setting_name(best)} | {best['critical_q_over_p_effect']:+.3g} ± "
                     f"{best['critical_q_over_p_ci']:.2g} | {best['wall_s']:.3g} | {ratio:.2g} |")
    if not any(effect["critical_q_over_p_ci"] is not None for effect in effects):
        lines += ["", "No knob value ran on two seeds the reference also finished on, so no effect has an "
                  "interval and no setting can be named (tradeoff.knob_seeds)."]
    return lines + [""]


def effect_cell(effect, metric):
    if effect[f"{metric}_effect"] is None:
        return ""
    text = f"{effect[f'{metric}_effect']:+.3g}"
    if effect[f"{metric}_ci"] is None:
        return text
    text += f" ± {effect[f'{metric}_ci']:.2g}"
    return f"**{text}**" if effect[f"{metric}_resolved"] else text


def effects_markdown(effects):
    lines = ["## Knob effects", "",
             "Each knob value's effect against the reference, paired by seed, ± the half-width of its 95 % "
             "interval; **bold**: resolved (the interval excludes 0 and the effect exceeds the reference's spread "
             "over seeds). An effect from one seed has no interval.", "",
             "| sample | knob | value | seeds | wall s | shear s per unit strain | median sweeps | "
             + " | ".join(EFFECT_METRICS) + " |", "|---|---|---|---:|---:|---:|---:|" + "---|" * len(EFFECT_METRICS)]
    for effect in effects:
        cost = [cell_3(effect[name]) for name in ("wall_s", "shear_s_per_strain", "median_sweeps")]
        lines.append("| " + " | ".join([effect["sample"], effect["knob"], effect["value"], str(effect["seeds"])] + cost
                                       + [effect_cell(effect, metric) for metric in EFFECT_METRICS]) + " |")
    return lines + [""]


def cell_3(value):
    return "" if value is None else f"{value:.3g}"


def to_markdown(rows, effects, study, provenance, empty_errors=None):
    """The answer, the knob effects, then each run's headline columns; the CSVs hold
    every metric, error and noise. empty_errors: {sample: why its errors are empty},
    from add_errors."""
    shown = ["critical_q_over_p", "z_end", "epsp_end", "max_overlap_over_d", "stress_mismatch"]
    unfinished = [row for row in rows if not row["finished"]]
    lines = [f"# Speed/accuracy trade study: study `{study}`", ""] + answer_markdown(effects)
    lines += effects_markdown(effects)
    lines += ["## Runs", "",
              "Each metric's error is against the mean of the sample's reference runs; `~` marks an error within "
              "the reference's spread over seeds (the sample standard deviation).", ""]
    if unfinished:
        lines += [f"{len(unfinished)} of the {len(rows)} runs did not finish: their rows say why, and they take no "
                  "part in the errors or the Pareto figure.", ""]
    for sample, why in sorted((empty_errors or {}).items()):
        lines += [f"{sample}: no errors: {why}.", ""]
    lines += ["| sample | knob | value | seed | wall s | particle-steps/s | median sweeps | "
              + " | ".join(f"{name} (error)" for name in shown) + " |",
              "|---|---|---|---:|---:|---:|---:|" + "---:|" * len(shown)]
    for row in rows:
        who = [row["sample"], row["knob"], str(row["value"]), str(row["seed"])]
        if not row["finished"]:
            reason = row["reason"].replace("|", "\\|")
            lines.append("| " + " | ".join(who + ["", "", "", f"did not finish: {reason}"] + [""] * (len(shown) - 1))
                         + " |")
            continue
        metrics = [f"{row[name]:.4g}" + ("" if row[f"{name}_error"] is None else
                                         f" ({row[f'{name}_error']:+.3g}{' ~' if row[f'{name}_below_noise'] else ''})")
                   for name in shown]
        lines.append("| " + " | ".join(who + [f"{row['wall_s']:.3g}", f"{row['particle_steps_per_s']:.4g}",
                                              f"{row['median_sweeps']:.4g}"] + metrics) + " |")
    lines += ["", "## Definitions", "", "```", DEFINITIONS.rstrip(), "```"]
    lines += ["", "## Provenance", ""] + [f"- {key}: `{value}`" for key, value in provenance.items()]
    return "\n".join(lines) + "\n"


def main(argv=None):
    parser = argparse.ArgumentParser(description=f"{__doc__}\n\n{DEFINITIONS}",
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--run", nargs=11, action="append", default=[],
                        metavar=("SAMPLE", "KNOB", "VALUE", "SEED", "STATUS", "SERIES_CSV", "SNAPSHOTS_CSV",
                                 "SHEAR_H5", "COMPRESS_H5", "COMPRESS_TSV", "SHEAR_TSV"),
                        help="one run of the trade study, its status (- : finished) and its files; repeatable")
    parser.add_argument("--study", required=True, help="the study's name, for the Markdown title")
    parser.add_argument("--critical-fraction", type=float, default=DEFAULT_CRITICAL_FRACTION,
                        help=f"critical state: eps_q >= F * max eps_q (default {DEFAULT_CRITICAL_FRACTION})")
    parser.add_argument("--csv", required=True, help="output: the table as CSV")
    parser.add_argument("--effects", required=True, help="output: the knob effects as CSV")
    parser.add_argument("--markdown", required=True, help="output: the answer, the effects and the table as Markdown")
    args = parser.parse_args(argv)
    if not 0 < args.critical_fraction < 1:
        raise SystemExit(f"error: --critical-fraction {args.critical_fraction}: must lie in (0, 1)")
    if not args.run:
        raise SystemExit("error: no --run given")

    rows, commits, first = [], set(), None
    for (sample, knob, value, seed, status_path, series_path, snapshots_path, shear_path, packing_path, compress_tsv,
         shear_tsv) in args.run:
        status = {"finished": True, "stage": "given"} if status_path == "-" else read_status(status_path)
        if not status["finished"]:
            rows.append(unfinished_row(sample, knob, value, seed, status))
            continue
        series = read_numeric(series_path, SERIES, "series")
        snapshots = read_numeric(snapshots_path, SNAPSHOTS, "snapshots")
        gaps, diameters = read_last_snapshot(shear_path)
        cost = measure_cost(read_wall_seconds(compress_tsv), read_wall_seconds(shear_tsv), len(diameters),
                            read_compress_steps(packing_path), series)
        rows.append(dict(sample=sample, knob=knob, value=value, seed=seed, finished=True, reason="", **cost,
                         **measure_run(series, snapshots, gaps, diameters, args.critical_fraction)))
        commits.add(provenance_of_h5(shear_path).get("git_commit", "?"))
        first = first or series_path
    empty_errors = add_errors(rows)
    finished = sum(row["finished"] for row in rows)
    provenance = {"program": "workflow/scripts/tradeoff_table.py", "study": args.study,
                  "series": f"polyshear export ({provenance_of_csv(first).get('program', '?') if first else '?'})",
                  "shear files": f"git {', '.join(sorted(commits)) or '?'}",
                  "runs": f"{len(rows)}, {finished} finished",
                  "critical state": f"mean over eps_q >= {args.critical_fraction:g} * max eps_q",
                  "error": "metric - mean of the sample's finished reference runs; noise: their sample standard "
                           "deviation"}
    effects = knob_effects(rows, empty_errors)
    write_text(args.csv, to_csv(rows, columns(), provenance))
    write_text(args.effects, to_csv(effects, effect_columns(), provenance))
    write_text(args.markdown, to_markdown(rows, effects, args.study, provenance, empty_errors))


def from_snakemake(rule):
    """Each row's status and cost benchmarks from the rule's input, its data files from
    its params (written only by the stages that finished; see workflow/rules/tradeoff.smk)."""
    files = zip(rule.input.status, rule.params.series, rule.params.snapshots, rule.params.shear, rule.params.packing,
                rule.input.compress_cost, rule.input.shear_cost)
    arguments = []
    for identity, paths in zip(rule.params.rows, files):
        arguments += ["--run", *identity, *paths]
    return arguments + ["--study", rule.params.study, "--critical-fraction", rule.params.critical_fraction,
                        "--csv", rule.output.csv, "--effects", rule.output.effects, "--markdown", rule.output.markdown]


if __name__ == "__main__":
    run(main, from_snakemake, globals())
