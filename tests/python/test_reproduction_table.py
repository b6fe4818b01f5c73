"""The reproduction table on synthetic tables with known answers."""
import json
import math

import h5py
import numpy as np
import pandas as pd
import pytest

import reproduction_table

HEADER = "# polyshear 0.1.0 (git abc)\n# seed: 3\n"
MISSING_S1 = "S1 not run in this study"


def write(path, table):
    path.write_text(HEADER + table.to_csv(index=False))
    return path


def series_table(epsq_max=0.4, rows=201):
    """q/p rises to 0.3 at eps_q = 0.1 then settles on 0.25 from eps_q = 0.2 on; eps_p
    is quadratic up to 0.1 (slope 0.05 at the peak), then flat; z = 4.2 late."""
    epsq = np.linspace(0, epsq_max, rows)
    q_over_p = np.where(epsq < 0.1, 3 * epsq, np.where(epsq < 0.2, 0.3 - 0.5 * (epsq - 0.1), 0.25))
    slope = np.where(epsq < 0.2, 0.05 + 0.0 * epsq, 0.0)
    epsp = np.cumsum(np.r_[0, slope[1:] * np.diff(epsq)])
    p = np.full(rows, 1e4)
    return pd.DataFrame({
        "time": epsq, "step": np.arange(rows), "eps1": epsq / 1.5, "eps2": -epsq / 3, "eps3": -epsq / 3,
        "epsp": epsp, "epsq": epsq, "p": p, "q": q_over_p * p, "q_over_p": q_over_p,
        "z": np.where(epsq >= 0.3, 4.2, 3.0), "inertial_number": np.full(rows, 2e-3),
        "vertical_strain": epsq / 1.5})


def snapshots_table():
    return pd.DataFrame({
        "snapshot": [0, 1, 2], "vertical_strain": [0.05, 0.2, 0.26], "epsq": [0.05, 0.32, 0.4],
        "epsp": 0.0, "p": 1e4, "q": 2500, "q_over_p": [0.2, 0.26, 0.24], "wall_p": 1e4, "wall_q_over_p": 0.25,
        "z": 4.2, "z_points": [4.2, 4.2, 4.2], "rattler_fraction": 0.1, "a": [0.1, 0.2, 0.3], "a_l": [0.0, 0.01, 0.03],
        "a_n": [0.1, 0.2, 0.22], "a_t": [0.01, 0.04, 0.06], "a_fit": 0.2, "a_l_fit": 0.0, "a_n_fit": 0.2,
        "a_t_fit": 0.05, "prediction": [0.2, 0.2, 0.3], "weak_fraction": [0.5, 0.6, 0.62],
        "beta": [1.0, 1.2, 1.0], "alpha": [0.0, 0.1, 0.0], "k_s": 1.0, "k_d": 0.0, "k_t": 0.0})


def connectivity_table():
    rows = []
    for snapshot, epsq, peak in [(0, 0.05, 2), (1, 0.32, 5), (2, 0.4, 5)]:
        for c in range(9):
            rows.append(dict(snapshot=snapshot, epsq=epsq, c=c, P=0.5 if c == peak else 0.5 / 8))
    return pd.DataFrame(rows)


def packing(path, particles=2000, report=None):
    report = report or {"solid_fraction": 0.58, "z": 4.5, "H0_over_mean_d": 27.0, "H_over_L": 2.1,
                        "box": [0.2, 0.25, 0.42]}
    with h5py.File(path, "w") as handle:
        handle.attrs["polyshear_kind"] = "packing"
        handle.create_group("particles").attrs["count"] = particles
        handle.create_group("stage").attrs["report"] = json.dumps(report)
        handle.create_group("provenance").attrs["git_commit"] = "abc"
    return path


def shapes_summary(path, command="build/polyshear shapes --count 3 --seed 1"):
    table = pd.DataFrame({"quantity": ["vertices", "faces"], "count": [3, 3], "mean": [21.0, 36.0],
                          "std": [1.0, 2.0], "min": [9, 14], "median": [21, 36], "max": [30, 56]})
    path.write_text(f"# program: polyshear\n# command: {command}\n" + table.to_csv(index=False))
    return path


def s2_files(tmp_path, run="S2", **changes):
    files = dict(series=write(tmp_path / f"{run}_series.csv", changes.get("series", series_table())),
                 snapshots=write(tmp_path / f"{run}_snapshots.csv", changes.get("snapshots", snapshots_table())),
                 connectivity=write(tmp_path / f"{run}_connectivity.csv", connectivity_table()),
                 packing=packing(tmp_path / f"{run}_compress.h5", particles=changes.get("particles", 2000)))
    return ["--sample", run, files["series"], files["snapshots"], files["connectivity"], files["packing"]]


def build(tmp_path, *samples, shapes=True):
    arguments = [str(argument) for argument in samples]
    if shapes:
        arguments += ["--shapes", str(shapes_summary(tmp_path / "shape_statistics.csv"))]
    arguments += ["--study", "synthetic", "--csv", str(tmp_path / "reproduction.csv"),
                  "--markdown", str(tmp_path / "reproduction.md")]
    reproduction_table.main(arguments)
    table = pd.read_csv(tmp_path / "reproduction.csv", comment="#", keep_default_na=False)
    return table


def row(table, quantity, sample):
    found = table[(table.quantity == quantity) & (table["sample"] == sample)]
    assert len(found) == 1, (quantity, sample)
    return found.iloc[0]


def value(cell):
    return float(cell) if cell != "" else None


def test_the_table_holds_the_known_values_and_deviations(tmp_path):
    table = build(tmp_path, *s2_files(tmp_path))
    assert list(table.columns) == ["quantity", "sample", "paper", "ours", "deviation", "note", "spread", "replicas"]
    assert set(table.replicas) == {1} and set(table.spread) == {""}
    # critical window: eps_q >= 0.75 * 0.4 = 0.3, where q/p = 0.25 and z = 4.2
    q = row(table, "q/p at the critical state", "S2")
    assert value(q.paper) == 0.23 and value(q.ours) == pytest.approx(0.25)
    assert value(q.deviation) == pytest.approx(0.02)
    phi = row(table, "phi0 (deg), friction angle at the critical state", "S2")
    assert value(phi.ours) == pytest.approx(math.degrees(math.asin(3 * 0.25 / 2.25)))
    assert value(phi.deviation) == pytest.approx(value(phi.ours) - 18)
    assert value(row(table, "z, coordination number at the critical state", "S2").ours) == pytest.approx(4.2)
    # psi at the peak (eps_q = 0.1): sin psi = 0.05
    psi = row(table, "psi (deg), dilation angle at the stress peak", "S2")
    assert value(psi.ours) == pytest.approx(math.degrees(math.asin(0.05)), rel=1e-6)
    assert "no stress peak" not in psi.note
    # the snapshots at eps_q 0.32 and 0.4 (>= 0.3) are averaged
    assert value(row(table, "a_n + a_t at the critical state", "S2").ours) == pytest.approx((0.24 + 0.28) / 2)
    assert value(row(table, "a + a_l at the critical state", "S2").ours) == pytest.approx((0.21 + 0.33) / 2)
    a_n = row(table, "a_n at the critical state", "S2")
    assert value(a_n.ours) == pytest.approx(0.21) and value(a_n.deviation) == pytest.approx(0.0, abs=1e-12)
    assert value(row(table, "a_t at the critical state", "S2").ours) == pytest.approx(0.05)
    assert value(row(table, "beta, exponential fall-off of strong forces", "S2").ours) == pytest.approx(1.1)
    assert value(row(table, "alpha, power law of weak forces", "S2").ours) == pytest.approx(0.05)
    assert value(row(table, "fraction of weak forces f_n < <f_n>", "S2").ours) == pytest.approx(0.61)
    ratio = row(table, "q/p over (2/5)(a + a_l + a_n + a_t), critical state", "S2")
    assert value(ratio.ours) == pytest.approx((0.26 / 0.2 + 0.24 / 0.3) / 2)
    assert value(row(table, "c at the peak of P(c), critical state", "S2").ours) == 5
    # the compression report and the particle count; relative deviations where the note says so
    assert value(row(table, "solid fraction after isotropic compression", "S2").deviation) == pytest.approx(-0.02)
    h0 = row(table, "H0/<d> after isotropic compression", "S2")
    assert value(h0.ours) == 27 and value(h0.deviation) == pytest.approx(-0.1)
    assert h0.note.startswith("relative deviation")
    assert value(row(table, "L/l, bottom side ratio after compression", "S2").ours) == pytest.approx(0.8)
    size = row(table, "number of particles", "S2")
    assert value(size.ours) == 2000 and value(size.deviation) == pytest.approx((2000 - 19998) / 19998)
    assert "sample size 2000 vs paper's 19 998" in size.note
    inertial = row(table, "inertial number I, mean over the test", "S2")
    assert value(inertial.ours) == pytest.approx(2e-3) and value(inertial.deviation) == pytest.approx(1.0)
    assert value(row(table, "vertical strain at the end of the test", "S2").ours) == pytest.approx(0.4 / 1.5)
    # a test past eps_q 0.3 gets no short-test note
    assert "short test" not in q.note
    # the shape library's rows
    vertices = row(table, "vertices per particle, mean", "S1")
    assert value(vertices.ours) == 21 and value(vertices.deviation) == 1
    assert "our shapes are generated, not scanned" in vertices.note
    assert value(row(table, "faces per particle, most", "S1").ours) == 56


def test_a_missing_s1_keeps_its_rows_with_ours_empty_and_the_note(tmp_path):
    table = build(tmp_path, *s2_files(tmp_path))
    s1 = table[table["sample"].isin(["S1", "S2/S1", "S1/S2"]) & ~table.quantity.str.contains("per particle")]
    assert len(s1) >= 20
    assert (s1.ours == "").all() and (s1.deviation == "").all()
    assert s1.note.str.contains(MISSING_S1).all()
    assert value(row(table, "q/p at the critical state", "S1").paper) == 0.46
    assert value(row(table, "k_s, simple contacts, critical state", "S1").paper) == 0.7
    markdown = (tmp_path / "reproduction.md").read_text()
    assert "study `synthetic`" in markdown and MISSING_S1 in markdown
    assert "| q/p at the critical state | S2 | 0.23 | 0.25 |  | +0.02 |" in markdown
    assert "S2 series" in markdown  # provenance


def test_no_sample_at_all_still_lists_every_paper_number(tmp_path):
    table = build(tmp_path, shapes=False)
    assert set(table["sample"]) == {"S1", "S2", "S2/S1", "S1/S2"}
    assert (table.ours == "").all()
    assert row(table, "q/p at the critical state", "S2").note == "S2 not run in this study"


def test_a_short_test_is_noted(tmp_path):
    table = build(tmp_path, *s2_files(tmp_path, series=series_table(epsq_max=0.08, rows=41)))
    q = row(table, "q/p at the critical state", "S2")
    assert "short test: eps_q reached 0.08, paper's critical state is at eps_q ~ 0.3" in q.note
    # q/p still rises at the end of this test
    psi = row(table, "psi (deg), dilation angle at the stress peak", "S2")
    assert "no stress peak within the test" in psi.note
    # the window starts at eps_q 0.06: the snapshots at 0.32 and 0.4 lie in it
    assert value(row(table, "a_t at the critical state", "S2").ours) == pytest.approx(0.05)


def test_the_last_snapshot_stands_in_where_none_lies_in_the_window(tmp_path):
    snapshots = snapshots_table()
    snapshots["epsq"] = [0.05, 0.1, 0.2]
    table = build(tmp_path, *s2_files(tmp_path, snapshots=snapshots))
    assert value(row(table, "a_t at the critical state", "S2").ours) == pytest.approx(0.06)


@pytest.mark.parametrize("which, column", [("series", "z"), ("snapshots", "beta"), ("connectivity", "P")])
def test_a_missing_column_stops_naming_the_file_and_column(tmp_path, which, column):
    arguments = s2_files(tmp_path)
    path = tmp_path / f"S2_{which}.csv"
    write(path, pd.read_csv(path, comment="#").drop(columns=[column]))
    with pytest.raises(SystemExit, match=rf"S2_{which}\.csv: missing columns \['{column}'\]"):
        build(tmp_path, *arguments)


def test_a_column_that_is_not_numeric_stops_naming_it(tmp_path):
    series = series_table().astype({"z": object})
    series.loc[3, "z"] = "many"
    with pytest.raises(SystemExit, match=r"S2_series\.csv: column 'z' is not numeric"):
        build(tmp_path, *s2_files(tmp_path, series=series))


def test_a_missing_file_stops_naming_it(tmp_path):
    arguments = s2_files(tmp_path)
    arguments[3] = tmp_path / "nowhere_snapshots.csv"
    with pytest.raises(SystemExit, match="nowhere_snapshots.csv: no such file"):
        build(tmp_path, *arguments)
    arguments = s2_files(tmp_path)
    arguments[5] = tmp_path / "no_compress.h5"
    with pytest.raises(SystemExit, match="no_compress.h5: no such file"):
        build(tmp_path, *arguments)


def test_a_packing_without_its_report_stops_naming_it(tmp_path):
    arguments = s2_files(tmp_path)
    with h5py.File(arguments[5], "a") as handle:
        del handle["stage"]
    with pytest.raises(SystemExit, match=r"compress.h5: no /stage@report"):
        build(tmp_path, *arguments)
    packing(arguments[5], report={"solid_fraction": 0.6})
    with pytest.raises(SystemExit, match=r"compress.h5: /stage@report lacks \['H0_over_mean_d'"):
        build(tmp_path, *arguments)


def s1_snapshots_table():
    """Class columns: the critical window (eps_q 0.32, 0.4) averages to f_s 0.6, f_d 0.2,
    f_t 0.2; q_s/p 0.1 and q_d/p + q_t/p 0.15; a'_s turns negative between eps_q 0.05
    (0.02) and 0.32 (-0.025) at 0.05 + 0.27 * 0.02/0.045 = 0.17."""
    table = snapshots_table()
    table = table.assign(z_points=[4.9, 5.0, 5.2], k_s=[0.75, 0.71, 0.69], k_d=[0.14, 0.15, 0.15], k_t=[0.11, 0.14, 0.16],
                         f_s=[0.7, 0.62, 0.58], f_d=[0.15, 0.2, 0.2], f_t=[0.15, 0.18, 0.22],
                         q_s_over_p=[0.1, 0.11, 0.09], q_d_over_p=[0.05, 0.07, 0.07], q_t_over_p=[0.05, 0.08, 0.08],
                         a_prime_s=[0.02, -0.025, -0.03], a_prime_d=[0.01, 0.03, 0.05], a_prime_t=[0.01, 0.04, 0.04],
                         k_s_strong=0.15, k_d_strong=[0.07, 0.08, 0.06], k_t_strong=[0.08, 0.1, 0.1],
                         k_s_weak=[0.6, 0.56, 0.54], k_d_weak=0.07, k_t_weak=[0.03, 0.05, 0.05])
    return table


def test_the_class_rows_of_s1_and_the_ratio_of_strengths(tmp_path):
    s2 = s2_files(tmp_path)
    folder = tmp_path / "s1"
    folder.mkdir()
    series = series_table()
    series["q_over_p"] *= 2
    s1 = ["--sample", "S1", write(folder / "S1_series.csv", series),
          write(folder / "S1_snapshots.csv", s1_snapshots_table()),
          write(folder / "S1_connectivity.csv", connectivity_table()), packing(folder / "compress.h5")]
    table = build(tmp_path, *s1, *s2)
    assert value(row(table, "f_s/f_t, critical state", "S1").ours) == pytest.approx(0.6 / 0.2)
    assert value(row(table, "f_s/f_d, critical state", "S1").ours) == pytest.approx(0.6 / 0.2)
    assert value(row(table, "f_s/(f_d + f_t), critical state", "S1").ours) == pytest.approx(1.5)
    assert value(row(table, "(q_d + q_t)/q_s, critical state (paper: above 1)", "S1").ours) == pytest.approx(1.5)
    a_d = row(table, "a'_d, signed fabric anisotropy of double contacts, critical state", "S1")
    assert value(a_d.ours) == pytest.approx(0.04) and value(a_d.deviation) == pytest.approx(0, abs=1e-12)
    assert value(row(table, "eps_q where a'_s turns negative", "S1").ours) == pytest.approx(0.05 + 0.27 * 0.02 / 0.045)
    assert value(row(table, "k_s^W, weak simple contacts, critical state", "S1").ours) == pytest.approx(0.55)
    assert value(row(table, "k_t^S/k_t^W, critical state", "S1").ours) == pytest.approx(2.0)
    assert value(row(table, "k_t, triple contacts, critical state", "S1").ours) == pytest.approx(0.15)
    points = row(table, "z in contact points (a double contact counts 2, a triple 3; paper: no number), critical state",
                 "S1")
    assert value(points.ours) == pytest.approx(5.1)
    assert value(row(table, "q/p(S1)/q/p(S2) at the critical state", "S1/S2").ours) == pytest.approx(2.0)
    peak = row(table, "q/p at the stress peak (paper: no number, see its Fig. 4)", "S1")
    assert value(peak.ours) > 0.5 and peak.paper == "" and peak.deviation == ""
    assert "the paper states no number" in peak.note
    # S2's table lacks the class columns: its S1-only rows do not exist, and nothing breaks
    assert "S2" not in set(table[table.quantity.str.startswith("f_s/f_t")]["sample"])


def test_replicas_give_their_mean_and_standard_deviation(tmp_path):
    # three replicas of S2 whose z at the critical state is 4.2, 4.6, 5.0 and sizes 2000, 2100, 2200
    runs = []
    for k, z in enumerate([4.2, 4.6, 5.0]):
        series = series_table()
        series["z"] = np.where(series["epsq"] >= 0.3, z, 3.0)
        runs += s2_files(tmp_path, run="S2" if k == 0 else f"S2-r{k + 1}", series=series, particles=2000 + 100 * k)
    table = build(tmp_path, *runs)
    z = row(table, "z, coordination number at the critical state", "S2")
    assert value(z.ours) == pytest.approx(4.6) and value(z.spread) == pytest.approx(0.4)
    assert z.replicas == 3 and "mean of 3 replicas" in z.note
    size = row(table, "number of particles", "S2")
    assert value(size.ours) == pytest.approx(2100) and value(size.spread) == pytest.approx(100)
    # a value the replicas share exactly has zero spread, not an empty cell
    q = row(table, "q/p at the critical state", "S2")
    assert value(q.ours) == pytest.approx(0.25) and value(q.spread) == pytest.approx(0, abs=1e-12)
    markdown = (tmp_path / "reproduction.md").read_text()
    assert "| 0.4 (3) |" in markdown


def test_a_ratio_row_propagates_the_two_samples_spreads(tmp_path):
    # S1's critical q/p 0.5, 0.6, 0.7 over three replicas, S2's 0.25, 0.25, 0.3: the
    # ratio of the means, with |r| sqrt((s1/m1)^2 + (s2/m2)^2) for its spread
    runs = []
    for k, (s1_level, s2_level) in enumerate([(0.5, 0.25), (0.6, 0.25), (0.7, 0.3)]):
        suffix = "" if k == 0 else f"-r{k + 1}"
        folder = tmp_path / f"replica{k + 1}"
        folder.mkdir()
        s1_series, s2_series = series_table(), series_table()
        s1_series["q_over_p"] = np.where(s1_series["epsq"] >= 0.2, s1_level, s1_series["q_over_p"])
        s2_series["q_over_p"] = np.where(s2_series["epsq"] >= 0.2, s2_level, s2_series["q_over_p"])
        runs += ["--sample", f"S1{suffix}", write(folder / "S1_series.csv", s1_series),
                 write(folder / "S1_snapshots.csv", s1_snapshots_table()),
                 write(folder / "S1_connectivity.csv", connectivity_table()), packing(folder / "S1_compress.h5")]
        runs += s2_files(folder, run=f"S2{suffix}", series=s2_series)
    table = build(tmp_path, *runs)
    s1_mean, s1_spread = 0.6, 0.1
    s2_mean, s2_spread = np.mean([0.25, 0.25, 0.3]), np.std([0.25, 0.25, 0.3], ddof=1)
    ratio = row(table, "q/p(S1)/q/p(S2) at the critical state", "S1/S2")
    assert value(ratio.ours) == pytest.approx(s1_mean / s2_mean)
    assert value(ratio.spread) == pytest.approx(s1_mean / s2_mean * math.hypot(s1_spread / s1_mean,
                                                                               s2_spread / s2_mean))
    assert ratio.replicas == 3 and "spread propagated" in ratio.note


def test_a_ratio_row_of_single_replicas_has_no_spread():
    assert reproduction_table.ratio_spread(2.0, (0.5, None), (0.25, 0.01)) is None
    assert reproduction_table.ratio_spread(2.0, (0.5, 0.1), (0.25, 0.0)) == pytest.approx(2.0 * 0.1 / 0.5)
