"""The reproduction table: every number Azema, Radjai & Saussine (2009) state that our
tables can give, beside ours and the deviation, one row per number and sample.

Inputs, per sample (`--sample NAME SERIES SNAPSHOTS CONNECTIVITY COMPRESS_H5`,
repeatable): the series, snapshot and connectivity tables of `polyshear export` and
`polyshear analyze`, and the compressed packing (its /stage@report). A sample the
paper has but the command does not name keeps its rows with `ours` empty
and a note saying why. `--shapes` names the shape-library summary
(shape_statistics.csv) for the paper's per-particle vertex and face counts.

Definitions:
  critical state  the mean over the last part of the test, the series rows (and the
                  snapshots) whose eps_q >= F * max eps_q of the series
                  (F = --critical-fraction, default 0.75); where no snapshot lies in
                  that window, the last snapshot.
  stress peak     the largest q/p of the series once smoothed by a running mean over
                  +-w in eps_q (w = --window, the half-width of fig06's estimator).
  psi             fig06's estimator: sin psi = d eps_p/d eps_q, the least-squares
                  slope over +-w in eps_q (the paper writes sin psi = eps_p/eps_q).
  k               the least-squares slope of phi against psi over the whole test
                  (paper Eq. sd: phi ~ k psi + phi0), both in degrees from fig06.
  deviation       ours - paper in the quantity's units; (ours - paper)/|paper| on the
                  rows whose note starts with "relative deviation".
  spread          the replicas' sample standard deviation (empty for one replica); on
                  a ratio row A/B, the ratio's, propagated to first order from A's and
                  B's (ratio_spread), its replicas the fewer of the two."""
import argparse
import csv
import io
import json
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from fig06_stress_dilatancy import dilation_angle, friction_angle  # noqa: E402
from outputs import (csv_comment, open_polyshear_h5, provenance_of_csv, provenance_of_h5, read_table,  # noqa: E402
                     run, sample_arguments, text, write_text)

SERIES = ["epsq", "epsp", "p", "q", "q_over_p", "z", "inertial_number", "vertical_strain"]
SNAPSHOTS = ["snapshot", "epsq", "q_over_p", "a", "a_l", "a_n", "a_t", "prediction", "weak_fraction",
             "beta", "alpha", "k_s", "k_d", "k_t", "z_points"]
CONNECTIVITY = ["snapshot", "epsq", "c", "P"]
REPORT = ["solid_fraction", "H0_over_mean_d", "H_over_L", "box"]
SHAPES = ["quantity", "count", "mean", "min", "max"]
PAPER_SAMPLES = ["S1", "S2"]
MISSING = {"S1": "S1 not run in this study", "S2": "S2 not run in this study"}
# the optional columns of the snapshot tables (written by polyshear analyze since the contact classes)
CLASS_COLUMNS = ["f_s", "f_d", "f_t", "q_s_over_p", "q_d_over_p", "q_t_over_p", "a_prime_s", "a_prime_d",
                 "a_prime_t", "k_s_strong", "k_d_strong", "k_t_strong", "k_s_weak", "k_d_weak", "k_t_weak"]
# the ratio rows (sample "A/B"): which value of each sample they divide
RATIO_OF = {"a_ratio": "a", "q_ratio": "q_over_p"}
DEFAULT_CRITICAL_FRACTION = 0.75
DEFAULT_WINDOW = 0.02  # as fig06's rule

# the paper's facts that the notes refer to
PAPER_PARTICLES = {"S1": 36933, "S2": 19998}  # §2 "Sample preparation"
PAPER_CRITICAL_EPSQ = 0.3  # §3: S2 "reaches the critical state with isochoric deformation at eps_q = 0.3";
#                            Figs 11 and 15 (polar plots, force pdfs) are "at eps_q = 0.3"

# (key, quantity, {sample: paper value}, deviation "abs" or "rel", which notes apply)
#   critical: a critical-state (or late-test) value, so a short test gets the note
#   library: from the shape library rather than the sample's tables
ROWS = [
    # §3, Fig. 4: "The critical-state strength in the case of polyhedra (~0.46) is twice as high as that of
    # spheres (~0.23)"
    ("q_over_p", "q/p at the critical state", {"S1": 0.46, "S2": 0.23}, "abs", "critical"),
    # §3: "At the critical state, we have phi = phi0 = 34° for S1 and phi0 = 18° for S2" (sin phi = 3q/(2p+q))
    ("phi0", "phi0 (deg), friction angle at the critical state", {"S1": 34.0, "S2": 18.0}, "abs", "critical"),
    # §3, Fig. 5: "psi ~ 5° for S1 and psi ~ 2.5° for S2 at the stress peak state"
    ("psi_peak", "psi (deg), dilation angle at the stress peak", {"S1": 5.0, "S2": 2.5}, "abs", "peak"),
    # §3, Eq. (sd), Fig. 6: phi ~ k psi + phi0, "k is a constant slightly smaller than 1 in both packings"
    ("k_dilatancy", "k in phi = k psi + phi0 (slope, whole test)", {"S1": 1.0, "S2": 1.0}, "abs", "slope"),
    # §4, Fig. 7: "We have z ~ 5.5 for polyhedra and z ~ 4 for spheres" (nearly constant along the test)
    ("z", "z, coordination number at the critical state", {"S1": 5.5, "S2": 4.0}, "abs", "critical"),
    # the same contacts counted by their points (double 2, triple 3), from the snapshots: the paper gives none
    ("z_points", "z in contact points (a double contact counts 2, a triple 3; paper: no number), critical state",
     {"S1": None, "S2": None}, "abs", "critical"),
    # §4, Fig. 8: P(c) at the critical state, "for both packings, we observe a peak centered on c = 4"
    ("pc_mode", "c at the peak of P(c), critical state", {"S1": 4.0, "S2": 4.0}, "abs", "critical"),
    # §5 (Origins of shear stress), Fig. 12: "In the critical state, we have a_n + a_t ~ 0.88 and a + a_l ~ 0.2
    # for polyhedra, a_n + a_t ~ 0.26 and a + a_l ~ 0.24 for spheres"
    ("force_anisotropy", "a_n + a_t at the critical state", {"S1": 0.88, "S2": 0.26}, "abs", "critical"),
    ("fabric_anisotropy", "a + a_l at the critical state", {"S1": 0.2, "S2": 0.24}, "abs", "critical"),
    # §5: "in the sphere packing a_t ~ 0.05 is much less important than a_n ~ 0.21"
    ("a_n", "a_n at the critical state", {"S2": 0.21}, "abs", "critical"),
    ("a_t", "a_t at the critical state", {"S2": 0.05}, "abs", "critical"),
    # §4 (Harmonic representation), Fig. 12: a "is systematically larger for spheres than for polyhedra (by a
    # factor 3 in the critical state)"
    ("a_ratio", "a(S2)/a(S1) at the critical state", {"S2/S1": 3.0}, "abs", "critical"),
    # §5, Fig. 13: q/p and (2/5)(a + a_l + a_n + a_t) "in quantitative agreement ... all along the shear"
    ("sff_ratio", "q/p over (2/5)(a + a_l + a_n + a_t), critical state", {"S1": 1.0, "S2": 1.0}, "abs",
     "critical"),
    # §6, Fig. 15 (at eps_q = 0.3): P(f_n) ~ exp(-beta f_n/<f_n>) above the mean, "beta ~ 0.9 for S1 and
    # beta ~ 1.1 for S2"
    ("beta", "beta, exponential fall-off of strong forces", {"S1": 0.9, "S2": 1.1}, "abs", "critical"),
    # §6: P(f_n) ~ (f_n/<f_n>)^alpha below the mean, "alpha = -0.24 for S1 and alpha = 0.05 for S2"
    ("alpha", "alpha, power law of weak forces", {"S1": -0.24, "S2": 0.05}, "abs", "critical"),
    # §6: "in both systems the fraction of weak forces (f_n < <f_n>) is about 60%"
    ("weak_fraction", "fraction of weak forces f_n < <f_n>", {"S1": 0.6, "S2": 0.6}, "abs", "critical"),
    # §7, Fig. 17: "the critical state is characterized by k_s ~ 0.7 et k_t ~ k_d ~ 0.15"
    ("k_s", "k_s, simple contacts, critical state", {"S1": 0.7}, "abs", "critical"),
    ("k_d", "k_d, double contacts, critical state", {"S1": 0.15}, "abs", "critical"),
    ("k_t", "k_t, triple contacts, critical state", {"S1": 0.15}, "abs", "critical"),
    # §7: "k_s declines during shear from 0.75 to 0.71 whereas k_d and k_t increase from 0.14 to 0.15 and from
    # 0.11 to 0.14"
    ("k_s_start", "k_s at the start of shear (first snapshot)", {"S1": 0.75}, "abs", "start"),
    ("k_d_start", "k_d at the start of shear (first snapshot)", {"S1": 0.14}, "abs", "start"),
    ("k_t_start", "k_t at the start of shear (first snapshot)", {"S1": 0.11}, "abs", "start"),
    # §7, Fig. 17: "f_s ... is nearly two times larger than f_t and 2.3 times larger than f_d in the critical
    # state. We have f_s ~ f_d + f_t", "the low level of the mean force (f_t < 0.3)"
    ("f_s_over_f_t", "f_s/f_t, critical state", {"S1": 2.0}, "abs", "critical"),
    ("f_s_over_f_d", "f_s/f_d, critical state", {"S1": 2.3}, "abs", "critical"),
    ("f_s_over_f_dt", "f_s/(f_d + f_t), critical state", {"S1": 1.0}, "abs", "critical"),
    ("f_t", "f_t, relative mean force of triple contacts, critical state (paper: below 0.3)", {"S1": 0.3}, "abs",
     "critical"),
    # §7, Fig. 16: "the double and triple contacts support together the largest portion of the overall shear
    # stress, i.e. q_d + q_t > q_s" (an inequality: paper 1 is its bound)
    ("q_dt_over_q_s", "(q_d + q_t)/q_s, critical state (paper: above 1)", {"S1": 1.0}, "abs", "critical"),
    # §7, Fig. 18: "a'_d and a'_t increase with shear strain and tend to the limit value ~ 0.04. As to a'_s, we
    # observe an initial increase followed by rapid decrease and change of sign at eps_q ~ 0.2"
    ("a_prime_d", "a'_d, signed fabric anisotropy of double contacts, critical state", {"S1": 0.04}, "abs",
     "critical"),
    ("a_prime_t", "a'_t, signed fabric anisotropy of triple contacts, critical state", {"S1": 0.04}, "abs",
     "critical"),
    ("a_prime_s_sign_change", "eps_q where a'_s turns negative", {"S1": 0.2}, "abs", "sign"),
    # §7, Fig. 21: "the proportion of weak simple contacts is quite high (~ 0.55). The proportions k_d^W et
    # k_d^S of weak and strong double contacts are identical (~ 0.07) ... (k_t^S ~ 2 k_t^W)"
    ("k_s_weak", "k_s^W, weak simple contacts, critical state", {"S1": 0.55}, "abs", "critical"),
    ("k_d_weak", "k_d^W, weak double contacts, critical state", {"S1": 0.07}, "abs", "critical"),
    ("k_d_strong", "k_d^S, strong double contacts, critical state", {"S1": 0.07}, "abs", "critical"),
    ("k_t_strong_over_weak", "k_t^S/k_t^W, critical state", {"S1": 2.0}, "abs", "critical"),
    # §3, Fig. 4: "The critical-state strength in the case of polyhedra (~0.46) is twice as high as that of
    # spheres (~0.23)"
    ("q_ratio", "q/p(S1)/q/p(S2) at the critical state", {"S1/S2": 2.0}, "abs", "critical"),
    # the stress peak of Fig. 4 (the paper states no number for it)
    ("q_over_p_peak", "q/p at the stress peak (paper: no number, see its Fig. 4)", {"S1": None, "S2": None},
     "abs", "peak"),
    # §2: "The initial value of the solid fraction is rho ~ 0.6 in both samples" (after isotropic compression)
    ("solid_fraction", "solid fraction after isotropic compression", {"S1": 0.6, "S2": 0.6}, "abs", "prepared"),
    # §2: "The initial configuration is defined by H0 ~ 30 D_M for S1 and for S2 with D_M the mean diameter"
    ("H0_over_d", "H0/<d> after isotropic compression", {"S1": 30.0, "S2": 30.0}, "rel", "prepared"),
    # §2: "an aspect ratio H/L ~ 2"
    ("H_over_L", "H/L after isotropic compression", {"S1": 2.0, "S2": 2.0}, "abs", "prepared"),
    # §2: "a nearly square bottom of side such that L ~ l"
    ("L_over_l", "L/l, bottom side ratio after compression", {"S1": 1.0, "S2": 1.0}, "abs", "prepared"),
    # §2: S1 "is composed of 36933 polyhedra", S2 "of 19998 spheres"
    ("particles", "number of particles", {"S1": 36933.0, "S2": 19998.0}, "rel", "size"),
    # §2: "Each simulation is stopped for a vertical deformation of 30%"
    ("vertical_strain", "vertical strain at the end of the test", {"S1": 0.3, "S2": 0.3}, "abs", "end"),
    # §2, Eq. (3): "In our simulations, we have I ~ 10^-3"
    ("inertial_number", "inertial number I, mean over the test", {"S1": 1e-3, "S2": 1e-3}, "rel", "test"),
    # §2: "The sample contains 7.1 10^5 vertices and more than 10^6 faces, the average numbers being 20 and 35"
    ("mean_vertices", "vertices per particle, mean", {"S1": 20.0}, "abs", "library"),
    ("mean_faces", "faces per particle, mean", {"S1": 35.0}, "abs", "library"),
    # §2: "Each particle has at most 70 faces and 37 vertices and at least 12 faces and 8 vertices"
    ("max_vertices", "vertices per particle, most", {"S1": 37.0}, "abs", "library"),
    ("min_vertices", "vertices per particle, fewest", {"S1": 8.0}, "abs", "library"),
    ("max_faces", "faces per particle, most", {"S1": 70.0}, "abs", "library"),
    ("min_faces", "faces per particle, fewest", {"S1": 12.0}, "abs", "library"),
]


# ---------------------------------------------------------------------------- reading

def read_numeric(path, columns, what):
    table = read_table(path, columns, what)[columns].copy()
    for column in columns:
        try:
            table[column] = table[column].astype(float)
        except (TypeError, ValueError):
            raise SystemExit(f"error: {path}: column '{column}' is not numeric")
    if table.empty:
        raise SystemExit(f"error: {path}: the {what} table is empty")
    return table


def read_report(path):
    """The compression report (/stage@report) and the particle count of a packing file."""
    with open_polyshear_h5(path, "packing") as handle:
        stage = handle.get("stage")
        if stage is None or "report" not in stage.attrs:
            raise SystemExit(f"error: {path}: no /stage@report (not a compressed packing)")
        try:
            report = json.loads(text(stage.attrs["report"]))
        except json.JSONDecodeError as error:
            raise SystemExit(f"error: {path}: /stage@report is not JSON ({error})")
        particles = handle.get("particles")
        if particles is None or "count" not in particles.attrs:
            raise SystemExit(f"error: {path}: no /particles@count")
        report["particles"] = int(particles.attrs["count"])
    missing = [key for key in REPORT if key not in report]
    if missing:
        raise SystemExit(f"error: {path}: /stage@report lacks {missing}")
    return report


def read_shapes(path):
    table = read_table(path, SHAPES, "shape statistics").set_index("quantity")
    missing = [name for name in ("vertices", "faces") if name not in table.index]
    if missing:
        raise SystemExit(f"error: {path}: no rows for {missing}")
    command = provenance_of_csv(path).get("command", "")
    return dict(
        mean_vertices=float(table.loc["vertices", "mean"]), mean_faces=float(table.loc["faces", "mean"]),
        max_vertices=float(table.loc["vertices", "max"]), min_vertices=float(table.loc["vertices", "min"]),
        max_faces=float(table.loc["faces", "max"]), min_faces=float(table.loc["faces", "min"]),
        count=int(table.loc["vertices", "count"]), imported="--import" in command)


# ---------------------------------------------------------------------------- measures

def running_mean(x, y, window):
    """y averaged over the points within +-window in x, at each point."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    reach = window * (1 + 1e-9)
    return np.array([np.nanmean(y[np.abs(x - centre) <= reach]) for centre in x])


def ratio(top, bottom):
    return top / bottom if bottom else None


def sign_change(epsq, values):
    """The eps_q where `values` first goes from positive to negative (linear between the
    two snapshots around it), None when it never does."""
    order = np.argsort(epsq)
    epsq, values = epsq[order], values[order]
    for k in range(1, len(values)):
        if values[k - 1] > 0 and values[k] <= 0:
            return float(epsq[k - 1] + (epsq[k] - epsq[k - 1]) * values[k - 1] / (values[k - 1] - values[k]))
    return None


def critical_state(series, fraction):
    """The series rows of the critical state: eps_q >= fraction x the test's largest eps_q."""
    epsq = series["epsq"].to_numpy()
    return series[epsq >= fraction * np.nanmax(epsq)]


def measure_sample(series, snapshots, connectivity, report, critical_fraction, window):
    """Every `ours` value of one sample, and the facts its notes need."""
    epsq = series["epsq"].to_numpy()
    max_epsq = float(np.nanmax(epsq))
    threshold = critical_fraction * max_epsq
    late = critical_state(series, critical_fraction)
    values = {}
    q_over_p = float(late["q_over_p"].mean())
    values["q_over_p"] = q_over_p
    values["phi0"] = float(friction_angle(1.0, q_over_p))
    values["z"] = float(late["z"].mean())

    psi = dilation_angle(series["epsq"], series["epsp"], window)
    phi = friction_angle(series["p"], series["q"])
    smooth = running_mean(epsq, series["q_over_p"].to_numpy(), window)
    peak = int(np.nanargmax(smooth))
    peak_epsq = float(epsq[peak])
    values["psi_peak"] = float(psi[peak]) if np.isfinite(psi[peak]) else None
    keep = np.isfinite(psi) & np.isfinite(phi)
    if keep.sum() >= 3 and np.ptp(psi[keep]) > 0:
        values["k_dilatancy"] = float(np.polyfit(psi[keep], phi[keep], 1)[0])
    else:
        values["k_dilatancy"] = None

    in_window = snapshots[snapshots["epsq"].to_numpy() >= threshold]
    if in_window.empty:
        in_window = snapshots.iloc[[-1]]
    values["force_anisotropy"] = float((in_window["a_n"] + in_window["a_t"]).mean())
    values["fabric_anisotropy"] = float((in_window["a"] + in_window["a_l"]).mean())
    for name in ("a", "a_n", "a_t", "beta", "alpha", "weak_fraction", "k_s", "k_d", "k_t", "z_points"):
        values[name] = float(in_window[name].mean())
    with np.errstate(divide="ignore", invalid="ignore"):
        values["sff_ratio"] = float((in_window["q_over_p"] / in_window["prediction"]).mean())
    first = snapshots.iloc[0]
    for name in ("k_s", "k_d", "k_t"):
        values[f"{name}_start"] = float(first[name])
    values["q_over_p_peak"] = float(smooth[peak])
    if all(column in snapshots.columns for column in CLASS_COLUMNS):
        late_mean = {name: float(in_window[name].mean()) for name in CLASS_COLUMNS}
        with np.errstate(divide="ignore", invalid="ignore"):
            values["f_s_over_f_t"] = ratio(late_mean["f_s"], late_mean["f_t"])
            values["f_s_over_f_d"] = ratio(late_mean["f_s"], late_mean["f_d"])
            values["f_s_over_f_dt"] = ratio(late_mean["f_s"], late_mean["f_d"] + late_mean["f_t"])
            values["q_dt_over_q_s"] = ratio(late_mean["q_d_over_p"] + late_mean["q_t_over_p"], late_mean["q_s_over_p"])
            values["k_t_strong_over_weak"] = ratio(late_mean["k_t_strong"], late_mean["k_t_weak"])
        for name in ("f_t", "a_prime_d", "a_prime_t", "k_s_weak", "k_d_weak", "k_d_strong"):
            values[name] = late_mean[name]
        values["a_prime_s_sign_change"] = sign_change(snapshots["epsq"].to_numpy(float),
                                                      snapshots["a_prime_s"].to_numpy(float))

    chosen = connectivity[connectivity["snapshot"].isin(in_window["snapshot"])]
    if chosen.empty:
        values["pc_mode"] = None
    else:
        p_of_c = chosen.groupby("c")["P"].mean()
        values["pc_mode"] = float(p_of_c.idxmax())

    values["solid_fraction"] = float(report["solid_fraction"])
    values["H0_over_d"] = float(report["H0_over_mean_d"])
    values["H_over_L"] = float(report["H_over_L"])
    box = report["box"]
    values["L_over_l"] = float(box[0]) / float(box[1])
    values["particles"] = float(report["particles"])
    values["vertical_strain"] = float(series["vertical_strain"].max())
    values["inertial_number"] = float(series["inertial_number"].mean())
    facts = dict(max_epsq=max_epsq, threshold=threshold, peak_epsq=peak_epsq,
                 peak_at_end=peak_epsq >= max_epsq - window, particles=int(report["particles"]),
                 first_snapshot_epsq=float(first["epsq"]),
                 window_snapshots=[float(e) for e in in_window["epsq"]])
    for name, value in list(values.items()):
        if value is not None and not math.isfinite(value):
            values[name] = None
    return values, facts


def combine_replicas(measured_runs):
    """{sample: (values, facts, spreads)} from {run: (values, facts)}: a sample's
    replicas (runs <sample>-r<k>) averaged key by key, with their standard deviation
    (None for one replica, or where a replica lacks the value); facts of the first."""
    grouped = {}
    for run_name, measured in measured_runs.items():
        grouped.setdefault(run_name.split("-r")[0], []).append(measured)
    combined = {}
    for sample, replicas in grouped.items():
        values, spreads = {}, {}
        for key in replicas[0][0]:
            numbers = [measured[0].get(key) for measured in replicas]
            known = None not in numbers
            values[key] = float(np.mean(numbers)) if known else None
            spreads[key] = float(np.std(numbers, ddof=1)) if known and len(numbers) > 1 else None
        facts = dict(replicas[0][1], replicas=len(replicas))
        combined[sample] = (values, facts, spreads)
    return combined


# ---------------------------------------------------------------------------- the table

def deviation(ours, paper, mode):
    if ours is None or paper is None:
        return None
    if mode == "rel":
        return (ours - paper) / abs(paper)
    return ours - paper


def sample_notes(sample, kind, facts, shapes):
    """The reasons, for one row of a sample that ran, in the order they matter."""
    notes = []
    if facts["replicas"] > 1 and kind != "library":
        notes.append(f"mean of {facts['replicas']} replicas")
    if kind in ("critical", "peak", "slope", "start", "sign") and facts["max_epsq"] < PAPER_CRITICAL_EPSQ:
        notes.append(f"short test: eps_q reached {facts['max_epsq']:.3g}, "
                     f"paper's critical state is at eps_q ~ {PAPER_CRITICAL_EPSQ:g}")
    if kind == "peak" and facts["peak_at_end"]:
        notes.append(f"no stress peak within the test: largest q/p at its end (eps_q {facts['peak_epsq']:.3g})")
    if kind == "start":
        notes.append(f"first snapshot at eps_q {facts['first_snapshot_epsq']:.3g}")
    paper_particles = PAPER_PARTICLES.get(sample)
    if kind == "size" and paper_particles:
        notes.append(f"sample size {facts['particles']} vs paper's {paper_particles:,}".replace(",", " "))
    elif paper_particles and kind != "library" and facts["particles"] < paper_particles / 2:
        notes.append(f"small sample: {facts['particles']} vs {paper_particles:,} particles".replace(",", " "))
    if sample == "S1" and shapes is not None and not shapes["imported"]:
        notes.append("our shapes are generated, not scanned")
    return notes


def ratio_spread(ratio, top, bottom):
    """The standard deviation of ratio = top/bottom when each varies as one replica does,
    to first order and independently (the two samples' packings are distinct):
    |ratio| sqrt((s_top/top)^2 + (s_bottom/bottom)^2). top and bottom are (mean, s.d.);
    None where either s.d. is unknown (one replica) or a mean is 0."""
    (top_mean, top_spread), (bottom_mean, bottom_spread) = top, bottom
    if ratio is None or top_spread is None or bottom_spread is None or not top_mean or not bottom_mean:
        return None
    return abs(ratio) * math.hypot(top_spread / top_mean, bottom_spread / bottom_mean)


def build_rows(measured, shapes):
    """measured: {sample: (values, facts, spreads)} for the samples that ran."""
    rows = []
    for key, quantity, papers, mode, kind in ROWS:
        for sample, paper in papers.items():
            notes = ["relative deviation"] if mode == "rel" else []
            ours = spread = None
            replicas = 1
            if kind == "library":
                if shapes is None:
                    notes.append("no shape-library summary given")
                else:
                    ours = shapes[key]
                    notes.append(f"from our library of {shapes['count']} shapes, not the S1 sample")
                    if not shapes["imported"]:
                        notes.append("our shapes are generated, not scanned")
            elif "/" in sample:
                numerator, denominator = sample.split("/")
                absent = [name for name in (numerator, denominator) if name not in measured]
                if absent:
                    notes += [MISSING.get(name, f"{name} not run") for name in absent]
                else:
                    base = RATIO_OF[key]
                    top, bottom = measured[numerator][0][base], measured[denominator][0][base]
                    ours = top / bottom if top is not None and bottom else None
                    spread = ratio_spread(ours, (top, measured[numerator][2].get(base)),
                                          (bottom, measured[denominator][2].get(base)))
                    replicas = min(measured[name][1]["replicas"] for name in (numerator, denominator))
                    if spread is not None:
                        notes.append("spread propagated from the two samples' (first order, independent)")
                    for name in (numerator, denominator):
                        notes += [note for note in sample_notes(name, kind, measured[name][1], shapes)
                                  if note not in notes]
            elif sample not in measured:
                notes.append(MISSING.get(sample, f"{sample} not run"))
            else:
                values, facts, spreads = measured[sample]
                ours, spread, replicas = values.get(key), spreads.get(key), facts["replicas"]
                if ours is None and key == "a_prime_s_sign_change" and key in values:
                    notes.append("a'_s does not turn negative within the test")
                elif ours is None and key not in values:
                    notes.append("our snapshot table lacks the contact-class columns")
                elif ours is None:
                    notes.append("cannot compute from our tables (too few points)")
                if paper is None:
                    notes.append("the paper states no number")
                notes += sample_notes(sample, kind, facts, shapes)
            rows.append(dict(quantity=quantity, sample=sample, paper=paper, ours=ours,
                             deviation=deviation(ours, paper, mode), mode=mode, note="; ".join(notes),
                             spread=spread, replicas=replicas))
    return rows


def number(value, digits=4):
    if value is None:
        return ""
    if abs(value) >= 1e4 and float(value).is_integer():
        return f"{int(value):,}".replace(",", " ")
    return f"{value:.{digits}g}"


def to_csv(rows, provenance):
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["quantity", "sample", "paper", "ours", "deviation", "note", "spread", "replicas"])
    for row in rows:
        def cell(key):
            return "" if row[key] is None else f"{row[key]:.10g}"
        writer.writerow([row["quantity"], row["sample"]] + [cell(key) for key in ("paper", "ours", "deviation")]
                        + [row["note"], cell("spread"), row["replicas"]])
    return csv_comment(provenance) + buffer.getvalue()


def markdown_cell(value):
    return str(value).replace("|", "\\|")


def to_markdown(rows, study, provenance, definitions):
    lines = [f"# Reproduction table: study `{study}`", "",
             "Azéma, Radjai & Saussine (2009), *Quasistatic rheology, force transmission and fabric properties "
             "of a packing of irregular polyhedral particles*, beside this study's results.", "",
             "| quantity | sample | paper | ours | ± s.d. (replicas) | deviation | note |",
             "|---|---|---:|---:|---:|---:|---|"]
    for row in rows:
        if row["deviation"] is None:
            shown = ""
        elif row["mode"] == "rel":
            shown = f"{100 * row['deviation']:+.3g} %"
        else:
            shown = f"{row['deviation']:+.3g}"
        lines.append("| " + " | ".join(markdown_cell(cell) for cell in (
            row["quantity"], row["sample"], number(row["paper"]), number(row["ours"]),
            f"{number(row['spread'], 2)} ({row['replicas']})" if row["spread"] is not None else "", shown,
            row["note"])) + " |")
    lines += ["", "## Definitions", ""] + [f"- {line}" for line in definitions]
    lines += ["", "## Provenance", ""] + [f"- {key}: `{value}`" for key, value in provenance.items()]
    return "\n".join(lines) + "\n"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--sample", nargs=5, action="append", default=[],
                        metavar=("NAME", "SERIES_CSV", "SNAPSHOTS_CSV", "CONNECTIVITY_CSV", "COMPRESS_H5"),
                        help="a run (S1, S2, or a replica S1-r2 ...) and its tables and compressed packing; "
                             "repeatable")
    parser.add_argument("--shapes", help="the shape-library summary, shape_statistics.csv")
    parser.add_argument("--study", required=True, help="the study's name, for the Markdown title")
    parser.add_argument("--critical-fraction", type=float, default=DEFAULT_CRITICAL_FRACTION,
                        help="critical state: the rows with eps_q >= F * max eps_q "
                             f"(default {DEFAULT_CRITICAL_FRACTION})")
    parser.add_argument("--window", type=float, default=DEFAULT_WINDOW,
                        help=f"half-width in eps_q of fig06's psi estimator and of the peak smoothing "
                             f"(default {DEFAULT_WINDOW})")
    parser.add_argument("--csv", required=True, help="output: the table as CSV")
    parser.add_argument("--markdown", required=True, help="output: the table as Markdown")
    args = parser.parse_args(argv)
    if not 0 < args.critical_fraction < 1:
        raise SystemExit(f"error: --critical-fraction {args.critical_fraction}: must lie in (0, 1)")
    if not args.window > 0:
        raise SystemExit(f"error: --window {args.window}: must be positive")
    names = [sample[0] for sample in args.sample]
    if len(set(names)) != len(names):
        raise SystemExit(f"error: --sample: a sample named twice in {names}")

    measured_runs, provenance = {}, {"program": "workflow/scripts/reproduction_table.py", "study": args.study}
    for name, series_path, snapshots_path, connectivity_path, compress_path in args.sample:
        series = read_numeric(series_path, SERIES, "series")
        present = read_table(snapshots_path, SNAPSHOTS, "snapshots").columns
        optional = [column for column in CLASS_COLUMNS if column in present]
        snapshots = read_numeric(snapshots_path, SNAPSHOTS + optional, "snapshots")
        connectivity = read_numeric(connectivity_path, CONNECTIVITY, "connectivity")
        report = read_report(compress_path)
        measured_runs[name] = measure_sample(series, snapshots, connectivity, report, args.critical_fraction,
                                             args.window)
        provenance[f"{name} series"] = f"{series_path} ({provenance_of_csv(series_path).get('program', '?')})"
        provenance[f"{name} snapshots"] = (f"{snapshots_path} "
                                           f"({provenance_of_csv(snapshots_path).get('program', '?')})")
        commit = provenance_of_h5(compress_path).get("git_commit", "?")
        provenance[f"{name} packing"] = f"{compress_path} (git {commit})"
    shapes = read_shapes(args.shapes) if args.shapes else None
    if args.shapes:
        provenance["shapes"] = f"{args.shapes} ({provenance_of_csv(args.shapes).get('program', '?')})"
    provenance["critical state"] = f"mean over eps_q >= {args.critical_fraction:g} * max eps_q"
    provenance["window"] = f"{args.window:g} (half-width in eps_q, psi estimator and peak smoothing)"
    provenance["deviation"] = "ours - paper; (ours - paper)/|paper| where the note says 'relative deviation'"

    measured = combine_replicas(measured_runs)
    rows = build_rows(measured, shapes)
    definitions = [
        f"critical state: the mean over the series rows (and snapshots) with eps_q >= {args.critical_fraction:g} "
        "x the test's largest eps_q; the last snapshot where none lies in that window"]
    for name, (_, facts) in measured_runs.items():
        definitions.append(f"{name}: largest eps_q {facts['max_epsq']:.3g}, window from eps_q {facts['threshold']:.3g}"
                           f", snapshots used at eps_q {', '.join(f'{e:.3g}' for e in facts['window_snapshots'])}")
    definitions += [
        f"psi: fig06's estimator, sin psi = d eps_p/d eps_q by least squares over +-{args.window:g} in eps_q "
        "(the paper writes sin psi = eps_p/eps_q), at the peak of q/p smoothed over the same window",
        "q/p, two stresses: the rows of q/p, phi0, psi and k use the series' q/p, from the internal stress "
        "(1/V) sum over particles of sum over their contacts of f (x) r, wall contacts included, which in "
        "equilibrium is the stress the walls exert: the sample's stress, as in the paper's Fig. 4; the row of q/p "
        "over (2/5)(a + a_l + a_n + a_t) uses the snapshots' q/p over particle pairs only, (1/V) sum f (x) l, "
        "the stress the anisotropies (also of particle pairs) predict. They differ by the walls' share, a few "
        "percent at 2000 grains and more in small samples (README, 'Two q/p')",
        "k: least-squares slope of phi against psi over the whole test (both from fig06)",
        "anisotropies: the fabric-tensor estimates (paper appendix), columns a, a_l, a_n, a_t",
        "contact classes (S1): ratios such as f_s/f_t are of the critical-state means; the eps_q where a'_s "
        "turns negative is interpolated linearly between the two snapshots around the first change of sign",
        "deviation: ours - paper, in the quantity's units; relative, (ours - paper)/|paper|, shown in %, "
        "where the note says so"]
    write_text(args.csv, to_csv(rows, provenance))
    write_text(args.markdown, to_markdown(rows, args.study, provenance, definitions))
    print(to_csv(rows, {}))


def from_snakemake(rule):
    return sample_arguments(rule, "series", "snapshots", "connectivity", "packing") + ["--shapes", rule.input.shapes, "--study", rule.params.study,
                    "--critical-fraction", rule.params.critical_fraction, "--window", rule.params.window,
                    "--csv", rule.output.csv, "--markdown", rule.output.markdown]


if __name__ == "__main__":
    run(main, from_snakemake, globals())
