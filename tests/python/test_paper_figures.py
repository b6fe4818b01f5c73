"""The scripts of paper figures 6, 8, 11 and 15 on small synthetic tables with known answers."""
import json
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest
from PIL import Image

import fig06_stress_dilatancy as fig06
import fig08_connectivity as fig08
import fig11_polar as fig11
import fig15_force_pdf as fig15

HEADER = "# polyshear 0.1.0 (git abc)\n# seed: 4\n"


def write(path, table):
    path.write_text(HEADER + table.to_csv(index=False))
    return path


def assert_written(png, pdf):
    image = Image.open(png)
    assert png.stat().st_size > 1000 and image.size[0] > 100
    assert pdf.read_bytes().startswith(b"%PDF")
    assert not list(png.parent.glob(".*tmp*")), "temporary files left behind"
    return json.loads(image.text["Description"])


def outputs(tmp_path, name):
    png, pdf = tmp_path / f"{name}.png", tmp_path / f"{name}.pdf"
    return png, pdf, ["--dpi", "50", "--output", str(png), "--output", str(pdf)]


# figure 6 -------------------------------------------------------------------------


def series(path, q_over_p=0.23, n=201):
    epsq = np.linspace(0, 0.4, n)
    table = pd.DataFrame({"time": epsq, "step": np.arange(n), "epsp": 0.3 * epsq - 0.5 * epsq**2, "epsq": epsq,
                          "p": np.full(n, 1e4), "q": np.full(n, q_over_p * 1e4), "z": np.full(n, 4.0)})
    return write(path, table)


def test_dilatancy_slope_is_exact_for_a_quadratic_at_interior_points():
    epsq = np.linspace(0, 0.4, 401)
    slope = fig06.local_slope(epsq, 0.3 * epsq - 0.5 * epsq**2, 0.02)
    interior = (epsq >= 0.02) & (epsq <= 0.38)
    assert interior.sum() > 300
    assert np.max(np.abs(slope[interior] - (0.3 - epsq[interior]))) < 1e-9
    # one-sided windows at the ends: a number, off by the curvature only
    assert np.isfinite(slope).all()
    assert slope[0] == pytest.approx(0.3, abs=0.011)
    psi = fig06.dilation_angle(epsq, 0.3 * epsq - 0.5 * epsq**2, 0.02)
    assert psi[200] == pytest.approx(np.degrees(np.arcsin(0.3 - 0.2)), abs=1e-7)


def test_dilatancy_slope_needs_three_points_in_the_window():
    slope = fig06.local_slope([0.0, 0.1, 0.2, 0.21, 0.22], [0, 1, 2, 3, 4], 0.025)
    assert np.isnan(slope[:2]).all() and slope[2:] == pytest.approx([100, 100, 100])


def test_friction_angle_of_the_papers_strengths():
    # sin phi = 3q/(2p+q): q/p = 0.23 -> 18.02 deg (the paper's 18), 0.46 -> 34.1 deg (34)
    assert fig06.friction_angle(1.0, 0.23) == pytest.approx(np.degrees(np.arcsin(0.69 / 2.23)), abs=1e-12)
    assert fig06.friction_angle(1.0, 0.23) == pytest.approx(18.02, abs=0.01)
    assert fig06.friction_angle(1.0, 0.46) == pytest.approx(34.1, abs=0.05)
    assert np.isnan(fig06.friction_angle([0.0], [1.0])).all()


def test_stress_dilatancy_figure_of_two_samples(tmp_path):
    series(tmp_path / "S1_series.csv", 0.46)
    series(tmp_path / "S2_series.csv", 0.23)
    png, pdf, rest = outputs(tmp_path, "fig06")
    fig06.main(["--sample", "S1", str(tmp_path / "S1_series.csv"), "--sample", "S2", str(tmp_path / "S2_series.csv"),
                "--window", "0.03", *rest])
    provenance = assert_written(png, pdf)
    assert provenance["S2"] == "polyshear 0.1.0 (git abc)" and provenance["window"] == "0.03"


def test_stress_dilatancy_refuses_bad_inputs(tmp_path):
    write(tmp_path / "bad_series.csv", pd.DataFrame({"epsq": [0.0, 0.1], "p": [1, 1], "q": [0.2, 0.2]}))
    with pytest.raises(SystemExit, match=r"bad_series\.csv: missing columns \['epsp'\]"):
        fig06.main(["--sample", "S2", str(tmp_path / "bad_series.csv"), "--output", str(tmp_path / "f.png")])
    with pytest.raises(SystemExit, match=r"absent_series\.csv: no such file"):
        fig06.main(["--sample", "S2", str(tmp_path / "absent_series.csv"), "--output", str(tmp_path / "f.png")])


# figure 8 -------------------------------------------------------------------------


def connectivity(path, last=(0.0, 0.1, 0.3, 0.4, 0.2)):
    rows = [dict(snapshot=0, epsq=0.1, c=c, P=P) for c, P in enumerate((0.1, 0.2, 0.4, 0.3))]
    rows += [dict(snapshot=1, epsq=0.3, c=c, P=P) for c, P in enumerate(last)]
    rows.append(dict(snapshot=1, epsq=0.3, c=len(last), P=np.nan))  # an empty class
    return write(path, pd.DataFrame(rows))


def test_connectivity_is_read_at_the_last_snapshot(tmp_path):
    epsq, c, P = fig08.last_connectivity(connectivity(tmp_path / "S2_connectivity.csv"))
    assert epsq == 0.3 and list(c) == [0, 1, 2, 3, 4] and list(P) == [0.0, 0.1, 0.3, 0.4, 0.2]


def test_connectivity_figure_of_two_samples(tmp_path):
    connectivity(tmp_path / "S1.csv", (0.0, 0.05, 0.1, 0.2, 0.3, 0.2, 0.15))
    connectivity(tmp_path / "S2.csv")
    png, pdf, rest = outputs(tmp_path, "fig08")
    fig08.main(["--sample", "S1", str(tmp_path / "S1.csv"), "--sample", "S2", str(tmp_path / "S2.csv"), *rest])
    assert assert_written(png, pdf)["S1"] == "polyshear 0.1.0 (git abc)"


def test_connectivity_refuses_bad_inputs(tmp_path):
    write(tmp_path / "bad_connectivity.csv", pd.DataFrame({"snapshot": [0], "epsq": [0.1], "c": [3]}))
    with pytest.raises(SystemExit, match=r"bad_connectivity\.csv: missing columns \['P'\]"):
        fig08.main(["--sample", "S2", str(tmp_path / "bad_connectivity.csv"), "--output", str(tmp_path / "f.png")])
    with pytest.raises(SystemExit, match=r"absent\.csv: no such file"):
        fig08.main(["--sample", "S2", str(tmp_path / "absent.csv"), "--output", str(tmp_path / "f.png")])


# figure 11 ------------------------------------------------------------------------

A, A_N, A_T, A_L, F0, L0 = 0.1, 0.3, 0.05, 0.02, 10.0, 0.04


def angular(path, bins=40, empty=()):
    """Bins of equal solid angle (equal widths in cos theta) drawn from the harmonic laws."""
    cosine = 1 - (2 * np.arange(bins) + 1) / bins
    theta = np.arccos(cosine)
    shape = 3 * cosine**2 - 1
    rows = []
    for snapshot, epsq in ((0, 0.1), (1, 0.3)):
        P = (1 + A * shape) / (4 * np.pi)
        table = pd.DataFrame({"snapshot": snapshot, "epsq": epsq, "theta": theta, "P": P,
                              "mean_length": L0 * (1 + A_L * shape), "mean_fn": F0 * (1 + A_N * shape),
                              "mean_ft": F0 * A_T * np.sin(2 * theta)})
        for k in empty:  # a bin without contacts
            table.loc[k, ["P", "mean_length", "mean_fn", "mean_ft"]] = [0.0, np.nan, np.nan, np.nan]
        rows.append(table)
    return write(path, pd.concat(rows))


def snapshots(path, snapshots=(0, 1), **overrides):
    table = pd.DataFrame({"snapshot": list(snapshots), "epsq": [0.1, 0.3][:len(snapshots)],
                          "a_fit": A, "a_n_fit": A_N, "a_t_fit": A_T, "a_l_fit": A_L, "beta": 1.1, "alpha": 0.05})
    for column, value in overrides.items():
        table[column] = value
    return write(path, table)


def test_weighted_mean_weights_by_P_and_skips_empty_bins():
    assert fig11.weighted_mean([1.0, 3.0, np.nan], [1.0, 3.0, 0.0]) == pytest.approx(2.5)
    assert np.isnan(fig11.weighted_mean([np.nan], [0.0]))


def test_harmonic_fits_follow_the_snapshot_anisotropies(tmp_path):
    bins, row = fig11.last_snapshot(angular(tmp_path / "a.csv"), snapshots(tmp_path / "s.csv"))
    assert (bins["snapshot"] == 1).all() and row["epsq"] == 0.3
    fits = fig11.harmonic_fits(bins, row, np.array([0.0, np.pi / 4, np.pi / 2]))
    assert fits["P"] == pytest.approx(np.array([1 + 2 * A, 1 + A / 2, 1 - A]) / (4 * np.pi))
    # f0 and l0: P-weighted means of the bins, the law's f0 times 1 + a a_n <Y^2>, <Y^2> = 4/5
    f0 = fig11.weighted_mean(bins["mean_fn"], bins["P"])
    assert f0 == pytest.approx(F0 * (1 + 0.8 * A * A_N), rel=2e-3)
    assert fits["mean_fn"] == pytest.approx(f0 * np.array([1 + 2 * A_N, 1 + A_N / 2, 1 - A_N]))
    assert fits["mean_ft"] == pytest.approx(f0 * A_T * np.array([0, 1, 0]), abs=1e-12)
    assert fits["mean_length"][0] == pytest.approx(fig11.weighted_mean(bins["mean_length"], bins["P"]) * (1 + 2 * A_L))


def test_polar_figure_with_empty_bins_and_two_samples(tmp_path):
    angular(tmp_path / "S1_angular.csv", empty=(0, 5, 39))
    angular(tmp_path / "S2_angular.csv", bins=8)
    snapshots(tmp_path / "S1_snapshots.csv")
    snapshots(tmp_path / "S2_snapshots.csv", a_t_fit=np.nan)  # a fit that is not a number is not drawn
    png, pdf, rest = outputs(tmp_path, "fig11")
    fig11.main(["--sample", "S1", str(tmp_path / "S1_angular.csv"), str(tmp_path / "S1_snapshots.csv"),
                "--sample", "S2", str(tmp_path / "S2_angular.csv"), str(tmp_path / "S2_snapshots.csv"), *rest])
    assert assert_written(png, pdf)["S1"]["angular"] == "polyshear 0.1.0 (git abc)"


def test_polar_figure_refuses_bad_inputs(tmp_path):
    angular(tmp_path / "angular.csv")
    snapshots(tmp_path / "snapshots.csv")
    out = ["--output", str(tmp_path / "f.png")]
    table = pd.read_csv(tmp_path / "angular.csv", comment="#").drop(columns="mean_ft")
    write(tmp_path / "bad_angular.csv", table)
    with pytest.raises(SystemExit, match=r"bad_angular\.csv: missing columns \['mean_ft'\]"):
        fig11.main(["--sample", "S2", str(tmp_path / "bad_angular.csv"), str(tmp_path / "snapshots.csv"), *out])
    write(tmp_path / "bad_snapshots.csv", pd.DataFrame({"snapshot": [1], "epsq": [0.3], "a_fit": [0.1]}))
    with pytest.raises(SystemExit, match=r"bad_snapshots\.csv: missing columns"):
        fig11.main(["--sample", "S2", str(tmp_path / "angular.csv"), str(tmp_path / "bad_snapshots.csv"), *out])
    snapshots(tmp_path / "first_only.csv", snapshots=(0,))
    with pytest.raises(SystemExit, match=r"first_only\.csv: no snapshot 1"):
        fig11.main(["--sample", "S2", str(tmp_path / "angular.csv"), str(tmp_path / "first_only.csv"), *out])
    with pytest.raises(SystemExit, match=r"absent\.csv: no such file"):
        fig11.main(["--sample", "S2", str(tmp_path / "absent.csv"), str(tmp_path / "snapshots.csv"), *out])


# figure 15 ------------------------------------------------------------------------

BETA, ALPHA, PRE_A, PRE_B = 1.1, -0.24, 2.0, 0.5


def force_pdf(path, zero_bins=True):
    """Linear bins following PRE_A exp(-BETA f) and log bins following PRE_B f^ALPHA, with
    empty bins (density 0) and one NaN among them."""
    rows = []
    for snapshot, epsq in ((0, 0.1), (1, 0.3)):
        f = np.arange(20) * 0.3 + 0.15
        density = np.where(f > 1, PRE_A * np.exp(-BETA * f), 0.7)
        if zero_bins:
            density[[3, 12]] = 0.0
        rows.append(pd.DataFrame({"snapshot": snapshot, "epsq": epsq, "bins": "linear", "f": f, "density": density}))
        f = np.geomspace(1e-3, 10, 20)
        density = np.where(f < 1, PRE_B * f**ALPHA, 0.01)
        if zero_bins:
            density[[0, 1]] = 0.0
            density[5] = np.nan
        rows.append(pd.DataFrame({"snapshot": snapshot, "epsq": epsq, "bins": "log", "f": f, "density": density}))
    return write(path, pd.concat(rows))


def test_force_pdf_fits_recover_the_prefactors(tmp_path):
    rows, row = fig15.last_pdf(force_pdf(tmp_path / "pdf.csv"), snapshots(tmp_path / "s.csv", beta=BETA, alpha=ALPHA))
    assert (rows["snapshot"] == 1).all() and (rows["density"] > 0).all()
    (_, tail_f, tail), (_, weak_f, weak) = fig15.fits(rows, row)
    assert tail_f[0] == 1 and tail == pytest.approx(PRE_A * np.exp(-BETA * tail_f), rel=1e-9)
    assert weak_f[-1] == pytest.approx(1) and weak == pytest.approx(PRE_B * weak_f**ALPHA, rel=1e-9)
    assert weak_f[0] == pytest.approx(rows[(rows.bins == "log")]["f"].min())


def test_force_pdf_fit_not_drawn_without_an_exponent(tmp_path):
    rows, row = fig15.last_pdf(force_pdf(tmp_path / "pdf.csv"), snapshots(tmp_path / "s.csv", beta=np.nan))
    assert [label for label, _, _ in fig15.fits(rows, row)] == [r"$f^{\alpha}$, $\alpha$ = 0.05"]


def test_force_pdf_figure_of_two_samples(tmp_path):
    force_pdf(tmp_path / "S1_pdf.csv")
    force_pdf(tmp_path / "S2_pdf.csv", zero_bins=False)
    snapshots(tmp_path / "S1_snapshots.csv", beta=0.9, alpha=-0.24)
    snapshots(tmp_path / "S2_snapshots.csv", alpha=np.nan)
    png, pdf, rest = outputs(tmp_path, "fig15")
    fig15.main(["--sample", "S1", str(tmp_path / "S1_pdf.csv"), str(tmp_path / "S1_snapshots.csv"),
                "--sample", "S2", str(tmp_path / "S2_pdf.csv"), str(tmp_path / "S2_snapshots.csv"), *rest])
    assert assert_written(png, pdf)["S2"]["force_pdf"] == "polyshear 0.1.0 (git abc)"


def test_force_pdf_figure_refuses_bad_inputs(tmp_path):
    snapshots(tmp_path / "snapshots.csv")
    out = ["--output", str(tmp_path / "f.png")]
    write(tmp_path / "bad_pdf.csv", pd.DataFrame({"snapshot": [0], "epsq": [0.1], "bins": ["log"], "f": [1.0]}))
    with pytest.raises(SystemExit, match=r"bad_pdf\.csv: missing columns \['density'\]"):
        fig15.main(["--sample", "S2", str(tmp_path / "bad_pdf.csv"), str(tmp_path / "snapshots.csv"), *out])
    force_pdf(tmp_path / "pdf.csv")
    write(tmp_path / "no_beta.csv", pd.DataFrame({"snapshot": [1], "epsq": [0.3], "alpha": [0.1]}))
    with pytest.raises(SystemExit, match=r"no_beta\.csv: missing columns \['beta'\]"):
        fig15.main(["--sample", "S2", str(tmp_path / "pdf.csv"), str(tmp_path / "no_beta.csv"), *out])
    (tmp_path / "empty.csv").write_text(HEADER)
    with pytest.raises(SystemExit, match=r"empty\.csv: cannot read"):
        fig15.main(["--sample", "S2", str(tmp_path / "empty.csv"), str(tmp_path / "snapshots.csv"), *out])


# the rules' argument lists ------------------------------------------------------------


class Files(list):
    """A list with named members, as Snakemake's rule.input and rule.output."""

    def __init__(self, items=(), **named):
        super().__init__(items)
        for key, value in named.items():
            setattr(self, key, value)


def test_scripts_run_from_a_snakemake_rule(tmp_path):
    series(tmp_path / "S2_series.csv")
    connectivity(tmp_path / "S2_connectivity.csv")
    angular(tmp_path / "S2_angular.csv")
    force_pdf(tmp_path / "S2_force_pdf.csv")
    snapshots(tmp_path / "S2_snapshots.csv")
    tables = {name: str(tmp_path / f"S2_{name}.csv") for name in ("series", "connectivity", "angular",
                                                                  "force_pdf", "snapshots")}
    cases = [
        (fig06, Files([tables["series"]]), dict(window=0.02)),
        (fig08, Files([tables["connectivity"]]), {}),
        (fig11, Files([tables["angular"], tables["snapshots"]], angular=[tables["angular"]],
                      snapshots=[tables["snapshots"]]), {}),
        (fig15, Files([tables["force_pdf"], tables["snapshots"]], force_pdf=[tables["force_pdf"]],
                      snapshots=[tables["snapshots"]]), {}),
    ]
    for module, inputs, params in cases:
        name = module.__name__
        png, pdf = tmp_path / f"{name}.png", tmp_path / f"{name}.pdf"
        rule = SimpleNamespace(input=inputs, output=Files([str(png), str(pdf)], png=str(png), pdf=str(pdf)),
                               params=SimpleNamespace(samples=["S2"], dpi=50, **params))
        module.main([str(argument) for argument in module.from_snakemake(rule)])
        assert_written(png, pdf)
