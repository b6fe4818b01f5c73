"""The trends table on reproduction tables with known answers: the paper's own numbers
satisfy every trend; flipping one value flips that trend alone; absent values say so;
with replicas, a margin beyond the combined scatter resolves and one within it does not."""
import math

import pandas as pd
import pytest

import reproduction_table
import trends_table


def reproduction_csv(path, ours, spreads=None, replicas=3):
    """A reproduction.csv of every row of reproduction_table.ROWS, `ours` from {(key, sample): value}; the
    rows in `spreads` ({(key, sample): s.d.}) as means of `replicas` replicas, the others of one."""
    spreads = spreads or {}
    rows = []
    for key, quantity, papers, *_ in reproduction_table.ROWS:
        for sample, paper in papers.items():
            value = ours.get((key, sample))
            spread = spreads.get((key, sample))
            rows.append(dict(quantity=quantity, sample=sample, paper=paper, ours=value, deviation=None, note="",
                             spread=spread, replicas=1 if spread is None else replicas))
    path.write_text("# program: workflow/scripts/reproduction_table.py\n# study: synthetic\n"
                    + pd.DataFrame(rows).to_csv(index=False))
    return path


# the paper's values where it states them, and values that show its inequalities where it states those
PAPER = {(key, sample): paper for key, _, papers, *_ in reproduction_table.ROWS for sample, paper in papers.items()
         if paper is not None}
PAPER.update({("sff_ratio", "S1"): 1.02, ("sff_ratio", "S2"): 0.97, ("q_dt_over_q_s", "S1"): 1.3,
              ("weak_fraction", "S1"): 0.61, ("weak_fraction", "S2"): 0.58})


def trends(tmp_path, ours, spreads=None):
    csv, markdown = tmp_path / "trends.csv", tmp_path / "trends.md"
    trends_table.main([str(reproduction_csv(tmp_path / "reproduction.csv", ours, spreads)), "--study", "synthetic",
                       "--csv", str(csv), "--markdown", str(markdown)])
    return pd.read_csv(csv, comment="#", keep_default_na=False), markdown.read_text()


def test_the_papers_own_numbers_satisfy_every_trend(tmp_path):
    table, markdown = trends(tmp_path, PAPER)
    assert list(table.columns) == trends_table.COLUMNS
    assert len(table) == len(trends_table.TRENDS)
    assert set(table.verdict) == {"holds"}, table[table.verdict != "holds"]
    assert f"{len(table)} hold, 0 do not, 0 are not resolved" in markdown
    # one replica: the verdicts of old, and the table says their scatter is unknown
    assert all(scatter.startswith("unknown: ") for scatter in table.scatter)
    assert table.set_index("test").loc["z(S1) > z(S2)", "scatter"] == "unknown: one replica of S1, S2"
    assert f"{len(table)} of the verdicts rest on values without a spread" in markdown


def test_flipping_one_value_flips_its_trends_alone(tmp_path):
    ours = dict(PAPER)
    ours[("z", "S2")] = 6.0  # spheres now with more contacts than polyhedra
    table, _ = trends(tmp_path, ours)
    failing = table[table.verdict == "does not hold"]
    assert list(failing.test) == ["z(S1) > z(S2)"]
    assert failing.iloc[0].ours == "5.5 vs 6"
    assert not (table.verdict == "not resolved").any()  # one replica: decided without scatter, as before


def test_comparable_anisotropies_have_stated_bounds(tmp_path):
    ours = dict(PAPER)
    ours[("force_anisotropy", "S2")] = 2 * ours[("fabric_anisotropy", "S2")]
    table, _ = trends(tmp_path, ours)
    row = table[table.test.str.contains("2/3 <")].iloc[0]
    assert row.verdict == "does not hold" and row.ours == "ratio 2"


def test_a_sample_not_run_cannot_tell(tmp_path):
    ours = {need: value for need, value in PAPER.items() if "S1" not in need[1]}
    table, markdown = trends(tmp_path, ours)
    s1 = table[table.test.str.contains("S1")]
    assert set(s1.verdict) == {"cannot tell"}
    assert all("S1)" in note for note in s1.note)
    assert set(table[table.test == "a_t(S2) < a_n(S2)/2"].verdict) == {"holds"}
    assert "cannot be told" in markdown


def test_a_reproduction_table_of_another_version_is_refused(tmp_path):
    path = tmp_path / "reproduction.csv"
    path.write_text("quantity,sample,paper,ours,deviation,note\nsomething new,S1,1,2,1,\n")
    with pytest.raises(SystemExit, match="unknown quantity 'something new'"):
        trends_table.main([str(path), "--study", "x", "--csv", str(tmp_path / "t.csv"),
                           "--markdown", str(tmp_path / "t.md")])


def row_of(table, test):
    return table.set_index("test").loc[test]


def test_a_difference_beyond_the_combined_scatter_resolves(tmp_path):
    spreads = {("q_over_p", "S1"): 0.03, ("q_over_p", "S2"): 0.04}
    table, _ = trends(tmp_path, PAPER, spreads)
    row = row_of(table, "q/p(S1) > q/p(S2)")
    assert row.verdict == "holds"  # 0.46 - 0.23 = 0.23 against sqrt(0.03^2 + 0.04^2) = 0.05
    assert row.scatter == "margin +0.23 against scatter 0.05"
    assert row.ours == "ratio 2"


def test_a_difference_within_the_combined_scatter_is_not_resolved(tmp_path):
    ours = dict(PAPER)
    ours[("z", "S1")], ours[("z", "S2")] = 5.5, 5.2
    spreads = {("z", "S1"): 0.4, ("z", "S2"): 0.3}
    table, markdown = trends(tmp_path, ours, spreads)
    row = row_of(table, "z(S1) > z(S2)")
    assert row.verdict == "not resolved"  # 0.3 against sqrt(0.4^2 + 0.3^2) = 0.5
    assert row.scatter == "margin +0.3 against scatter 0.5" and row.ours == "5.5 vs 5.2"
    assert "0 do not, 1 are not resolved" in markdown
    assert f"{len(table) - 1} of the verdicts rest on values without a spread" in markdown


def test_a_difference_against_the_trend_beyond_the_scatter_does_not_hold(tmp_path):
    ours = dict(PAPER)
    ours[("z", "S1")], ours[("z", "S2")] = 4.0, 5.0
    table, _ = trends(tmp_path, ours, {("z", "S1"): 0.3, ("z", "S2"): 0.4})
    row = row_of(table, "z(S1) > z(S2)")
    assert row.verdict == "does not hold" and row.scatter == "margin -1 against scatter 0.5"


def test_one_sample_of_one_replica_keeps_the_verdict_without_scatter(tmp_path):
    ours = dict(PAPER)
    ours[("z", "S1")], ours[("z", "S2")] = 5.5, 5.4  # a margin far inside S1's scatter, but S2 has no spread
    table, _ = trends(tmp_path, ours, {("z", "S1"): 1.0})
    row = row_of(table, "z(S1) > z(S2)")
    assert row.verdict == "holds" and row.scatter == "unknown: one replica of S2"


def test_a_ratio_within_bounds_propagates_the_spreads(tmp_path):
    test = "2/3 < (a_n + a_t)/(a + a_l) < 3/2 in S2"
    force, fabric = PAPER[("force_anisotropy", "S2")], PAPER[("fabric_anisotropy", "S2")]  # ratio 1.083
    small, _ = trends(tmp_path, PAPER, {("force_anisotropy", "S2"): 0.01, ("fabric_anisotropy", "S2"): 0.01})
    assert row_of(small, test).verdict == "holds"
    wide, _ = trends(tmp_path, PAPER, {("force_anisotropy", "S2"): 0.1, ("fabric_anisotropy", "S2"): 0.1})
    row = row_of(wide, test)
    r = force / fabric
    scatter = r * math.hypot(0.1 / force, 0.1 / fabric)  # 0.61 > the margins 0.417 to either bound
    assert row.verdict == "not resolved"
    assert row.scatter == (f"margin {r - 2 / 3:+.3g} against scatter {scatter:.3g}; "
                           f"margin {1.5 - r:+.3g} against scatter {scatter:.3g}")


def test_a_conjunction_fails_on_one_resolved_failure_and_is_unresolved_on_one_doubt(tmp_path):
    test = "f_s/f_t > 1 and f_s/f_d > 1 in S1"
    spreads = {("f_s_over_f_t", "S1"): 0.1, ("f_s_over_f_d", "S1"): 0.1}
    doubt = dict(PAPER)
    doubt[("f_s_over_f_d", "S1")] = 1.05
    assert row_of(trends(tmp_path, doubt, spreads)[0], test).verdict == "not resolved"
    failure = dict(PAPER)
    failure[("f_s_over_f_d", "S1")] = 0.5
    assert row_of(trends(tmp_path, failure, spreads)[0], test).verdict == "does not hold"


def test_the_margin_scatter_of_a_linear_test_is_exact():
    margins = lambda a_t, a_n: [a_n / 2 - a_t]  # noqa: E731, the test a_t(S2) < a_n(S2)/2
    [scatter] = trends_table.margin_scatters(margins, [0.05, 0.21], [0.02, 0.06])
    assert scatter == pytest.approx(math.hypot(0.02, 0.06 / 2), rel=1e-9)


def test_a_ratio_row_is_decided_on_its_own_spread(tmp_path):
    ratio = PAPER[("a_ratio", "S2/S1")]
    spreads = {need: 0.01 for need in PAPER}
    table, _ = trends(tmp_path, PAPER, spreads)
    row = row_of(table, "a(S2)/a(S1) > 1")
    assert row.verdict == "holds" and row.scatter == f"margin {ratio - 1:+.3g} against scatter 0.01"
    spreads[("a_ratio", "S2/S1")] = 1.5 * (ratio - 1)
    table, _ = trends(tmp_path, PAPER, spreads)
    assert row_of(table, "a(S2)/a(S1) > 1").verdict == "not resolved"


def test_a_ratio_row_of_a_single_replica_says_so(tmp_path):
    spreads = {need: 0.01 for need in PAPER if "/" not in need[1]}
    table, _ = trends(tmp_path, PAPER, spreads)
    row = row_of(table, "a(S2)/a(S1) > 1")
    assert row.verdict == "holds" and row.scatter == "unknown: one replica of S2/S1"
    assert set(table.verdict) == {"holds"}
