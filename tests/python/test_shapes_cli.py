"""`polyshear shapes` and `polyshear inspect` as a user runs them."""
import numpy as np
import pandas as pd
import pytest
from outputs import provenance_of_h5


def make_library(polyshear, directory, seed, count=30):
    directory.mkdir(parents=True, exist_ok=True)
    # same relative output name in both directories: the command line, which is part
    # of the provenance, is then the same too
    polyshear("shapes", "--count", count, "--seed", seed, "-o", "shapes.h5", cwd=directory)
    return (directory / "shapes.h5").read_bytes()


def test_same_seed_gives_byte_identical_library(polyshear, tmp_path):
    assert make_library(polyshear, tmp_path / "a", 3) == make_library(polyshear, tmp_path / "b", 3)


def test_other_seed_gives_another_library(polyshear, tmp_path):
    assert make_library(polyshear, tmp_path / "a", 3) != make_library(polyshear, tmp_path / "b", 4)


def test_paper_library_meets_the_paper_counts(polyshear, tmp_path):
    polyshear("shapes", "--count", 1000, "--seed", 1, "-o", tmp_path / "s.h5", "--stats", tmp_path / "s.csv")
    table = pd.read_csv(tmp_path / "s.csv", comment="#")
    assert len(table) == 1000
    assert table.vertices.between(8, 37).all() and table.faces.between(12, 70).all()
    assert abs(table.vertices.mean() - 20) <= 1.5
    assert abs(table.faces.mean() - 35) <= 3
    assert set(["vertices", "faces", "volume", "elongation", "flatness"]) <= set(table.columns)


def test_library_records_provenance(polyshear, tmp_path):
    polyshear("shapes", "--count", 5, "--seed", 9, "-o", tmp_path / "s.h5", "--provenance-config", '{"study": "x"}')
    provenance = provenance_of_h5(tmp_path / "s.h5")
    assert provenance["seed"] == "9"
    assert provenance["config"] == '{"study": "x"}'
    assert "shapes --count 5 --seed 9" in provenance["command"]
    assert provenance["git_commit"] and "cgal" in provenance["libraries"]


def test_bad_provenance_config_is_refused(polyshear, tmp_path):
    result = polyshear("shapes", "--count", 5, "-o", tmp_path / "s.h5", "--provenance-config", "{oops", check=False)
    assert result.returncode != 0 and "not valid JSON" in result.stderr


def test_import_takes_the_hull_of_a_non_convex_grain(polyshear, tmp_path):
    # a unit cube with one vertex pushed inwards below the surface: not convex
    corners = [(x, y, z) for x in (0, 1) for y in (0, 1) for z in (0, 1)] + [(0.5, 0.5, 0.6)]
    faces = [(1, 3, 4, 2), (5, 6, 8, 7), (1, 2, 6, 5), (3, 7, 8, 4), (1, 5, 7, 3), (2, 4, 8, 6)]
    mesh = tmp_path / "grain.obj"
    mesh.write_text("".join(f"v {x} {y} {z}\n" for x, y, z in corners) +
                    "".join("f " + " ".join(map(str, f)) + "\n" for f in faces))
    result = polyshear("shapes", "--import", mesh, "-o", tmp_path / "s.h5", "--stats", tmp_path / "s.csv")
    assert "not convex" in result.stderr
    table = pd.read_csv(tmp_path / "s.csv", comment="#")
    assert table.vertices[0] == 8 and table.faces[0] == 12
    # d = 1: the cube's half diagonal is 0.5, so its side is 1/sqrt(3)
    assert table.volume[0] == pytest.approx(3 ** -1.5, rel=1e-12)


def test_import_of_a_missing_mesh_is_refused(polyshear, tmp_path):
    result = polyshear("shapes", "--import", tmp_path / "absent.off", "-o", tmp_path / "s.h5", check=False)
    assert result.returncode != 0 and "absent.off" in result.stderr


@pytest.mark.parametrize("damage", ["truncated", "garbage", "missing", "empty"])
def test_inspect_names_a_bad_file_in_one_line(polyshear, tmp_path, damage):
    make_library(polyshear, tmp_path, 1)
    bad = tmp_path / "bad.h5"
    good = (tmp_path / "shapes.h5").read_bytes()
    if damage == "truncated":
        bad.write_bytes(good[: len(good) // 3])
    elif damage == "garbage":
        bad.write_bytes(bytes(np.random.default_rng(0).integers(0, 256, 4096, dtype=np.uint8)))
    elif damage == "empty":
        bad.write_bytes(b"")
    result = polyshear("inspect", bad, check=False)
    assert result.returncode == 1
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("polyshear: error: ") and "bad.h5" in lines[0], result.stderr
    assert "HDF5-DIAG" not in result.stderr


def test_inspect_summarises_a_library(polyshear, tmp_path):
    make_library(polyshear, tmp_path, 1, count=10)
    result = polyshear("inspect", tmp_path / "shapes.h5")
    assert "kind: shape-library" in result.stdout and "shapes: 10" in result.stdout
