"""bench/yade_peer.sh, the Yade peer comparison: its usage, its skip without Yade, the
box it reads from a packing and the wall-stress invariants it gives both codes.
Running Yade itself is a benchmark, not a test (docs/benchmarks.md)."""
import importlib.util
import json
import math
import subprocess

from conftest import PYTHON, ROOT

SCRIPT = ROOT / "bench" / "yade_peer.sh"
COMPARE = ROOT / "bench" / "yade_compare.py"


def compare_module():
    spec = importlib.util.spec_from_file_location("yade_compare", COMPARE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_help_lists_the_options():
    result = subprocess.run(["bash", SCRIPT, "--help"], capture_output=True, text=True)
    assert result.returncode == 0
    for option in ("--packing", "--strain", "--threads", "--out", "--polyshear", "--yade"):
        assert option in result.stdout


def test_without_yade_it_says_skipped_and_exits_0(tmp_path):
    result = subprocess.run(["bash", SCRIPT, "--packing", tmp_path / "none.h5", "--yade", tmp_path / "no-yade"],
                            capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert "SKIPPED: Yade is not installed" in result.stdout
    assert not (tmp_path / "out").exists()


def test_an_unknown_option_is_bad_usage():
    result = subprocess.run(["bash", SCRIPT, "--no-such-option"], capture_output=True, text=True)
    assert result.returncode == 2
    assert "unknown option" in result.stderr


def test_box_is_the_inner_faces_of_the_walls(polyshear, tmp_path):
    table = tmp_path / "p.csv"
    table.write_text("x,y,z,d\n0.2,0.3,0.25,0.1\n0.5,0.5,0.6,0.2\n")
    polyshear("import", table, "--box", "0,0.1,0,1,1.1,2", "-o", tmp_path / "packing.h5")
    result = subprocess.run([PYTHON, COMPARE, "box", tmp_path / "packing.h5", tmp_path / "box.json"],
                            capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    box = json.loads((tmp_path / "box.json").read_text())
    assert box["lo"] == [0, 0.1, 0] and box["hi"] == [1, 1.1, 2]
    assert box["particles"] == 2
    assert math.isclose(box["solid_fraction"], math.pi / 6 * (0.1 ** 3 + 0.2 ** 3) / 2)


def test_invariants_take_sigma1_from_the_top_wall():
    stresses = compare_module().stresses
    # walls x-, x+, y-, y+, z-, z+: the bottom (z-) is not used
    s1, s2, s3, p, q = stresses([10, 12, 9, 9, 99, 30])
    assert (s1, s2, s3) == (30, 11, 9)
    assert q == 7 and p == 50 / 3
