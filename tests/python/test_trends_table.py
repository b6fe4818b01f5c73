"""The trends table on reproduction tables with known answers: the paper's own numbers
satisfy every trend; flipping one value flips that trend alone; absent values say so."""
import pandas as pd
import pytest

import reproduction_table
import trends_table


def reproduction_csv(path, ours):
    """A reproduction.csv of every row of reproduction_table.ROWS, `ours` from {(key, sample): value}."""
    rows = []
    for key, quantity, papers, *_ in reproduction_table.ROWS:
        for sample, paper in papers.items():
            value = ours.get((key, sample))
            rows.append(dict(quantity=quantity, sample=sample, paper=paper, ours=value, deviation=None, note="",
                             spread=None, replicas=1))
    path.write_text("# program: workflow/scripts/reproduction_table.py\n# study: synthetic\n"
                    + pd.DataFrame(rows).to_csv(index=False))
    return path


# the paper's values where it states them, and values that show its inequalities where it states those
PAPER = {(key, sample): paper for key, _, papers, *_ in reproduction_table.ROWS for sample, paper in papers.items()
         if paper is not None}
PAPER.update({("sff_ratio", "S1"): 1.02, ("sff_ratio", "S2"): 0.97, ("q_dt_over_q_s", "S1"): 1.3,
              ("weak_fraction", "S1"): 0.61, ("weak_fraction", "S2"): 0.58})


def trends(tmp_path, ours):
    csv, markdown = tmp_path / "trends.csv", tmp_path / "trends.md"
    trends_table.main([str(reproduction_csv(tmp_path / "reproduction.csv", ours)), "--study", "synthetic",
                       "--csv", str(csv), "--markdown", str(markdown)])
    return pd.read_csv(csv, comment="#", keep_default_na=False), markdown.read_text()


def test_the_papers_own_numbers_satisfy_every_trend(tmp_path):
    table, markdown = trends(tmp_path, PAPER)
    assert list(table.columns) == trends_table.COLUMNS
    assert len(table) == len(trends_table.TRENDS)
    assert set(table.verdict) == {"holds"}, table[table.verdict != "holds"]
    assert f"{len(table)} hold, 0 do not, 0 cannot be told" in markdown


def test_flipping_one_value_flips_its_trends_alone(tmp_path):
    ours = dict(PAPER)
    ours[("z", "S2")] = 6.0  # spheres now with more contacts than polyhedra
    table, _ = trends(tmp_path, ours)
    failing = table[table.verdict == "does not hold"]
    assert list(failing.test) == ["z(S1) > z(S2)"]
    assert failing.iloc[0].ours == "5.5 vs 6"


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
