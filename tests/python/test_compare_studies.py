"""tools/compare_studies.py on two synthetic reproduction tables whose verdicts are known
by hand, and on a file that is not a reproduction table."""
import math
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tools"))
import compare_studies  # noqa: E402

SCRIPT = ROOT / "tools" / "compare_studies.py"


def table(rows):
    return pd.DataFrame(rows, columns=["quantity", "sample", "paper", "ours", "deviation", "note", "spread", "replicas"])


def write(path, rows):
    path.write_text("# program: synthetic\n" + table(rows).to_csv(index=False))
    return path


OLD = [["q/p", "S1", 0.46, 0.473, 0, "", 0.006, 3],   # moves 0.013 against sqrt(0.006² + 0.001²) = 0.0061
       ["q/p", "S2", 0.23, 0.242, 0, "", 0.001, 3],   # moves 0.002 against 0.010
       ["z", "S1", 5.5, 3.8, 0, "", None, 1],         # one replica: no spread
       ["k_s", "S1", 0.7, 0.16, 0, "", 0.01, 3]]      # absent from the new table
NEW = [["q/p", "S1", 0.46, 0.460, 0, "", 0.001, 3],
       ["q/p", "S2", 0.23, 0.244, 0, "", 0.010, 3],
       ["z", "S1", 5.5, 3.78, 0, "", 0.02, 3]]


def test_verdicts_follow_the_combined_scatter():
    rows = compare_studies.compare(table(OLD), table(NEW)).set_index(["quantity", "sample"])
    assert len(rows) == 3
    assert rows.loc[("q/p", "S1"), "verdict"] == "outside"
    assert rows.loc[("q/p", "S1"), "difference"] == pytest.approx(-0.013)
    assert rows.loc[("q/p", "S1"), "scatter"] == pytest.approx(math.hypot(0.006, 0.001))
    assert rows.loc[("q/p", "S2"), "verdict"] == "inside"
    assert rows.loc[("z", "S1"), "verdict"] == "no spread"


def test_a_difference_equal_to_its_scatter_is_inside():
    old = [["x", "S1", None, 1.0, 0, "", 0.3, 3]]
    new = [["x", "S1", None, 1.5, 0, "", 0.4, 3]]
    rows = compare_studies.compare(table(old), table(new))
    assert rows.loc[0, "scatter"] == pytest.approx(0.5)
    assert rows.loc[0, "verdict"] == "inside"


def test_the_command_prints_one_markdown_row_per_shared_row(tmp_path):
    result = subprocess.run([sys.executable, str(SCRIPT), str(write(tmp_path / "a.csv", OLD)),
                             str(write(tmp_path / "b.csv", NEW)), "--labels", "old", "new", "--quantity", "q/p"],
                            capture_output=True, text=True, check=True)
    lines = result.stdout.strip().splitlines()
    assert lines[0].startswith("| quantity | sample | paper | old | new |")
    assert len(lines) == 2 + 2
    assert "| q/p | S1 | 0.46 | 0.473 ± 0.006 (3) | 0.46 ± 0.001 (3) | -0.013 | 0.0061 | outside |" in lines


def test_a_file_that_is_not_a_reproduction_table_is_named(tmp_path):
    bad = tmp_path / "series.csv"
    bad.write_text("strain,q_over_p\n0,0\n")
    result = subprocess.run([sys.executable, str(SCRIPT), str(bad), str(write(tmp_path / "b.csv", NEW))],
                            capture_output=True, text=True)
    assert result.returncode != 0
    assert "series.csv" in result.stderr and "not a reproduction table" in result.stderr
