"""bench/siconos_fclib.py: its scoring of impulses on a problem solved by hand, its
message for a file that is no fclib problem or has no guess, and, where Siconos is
installed, a solve of that problem to its known answer, from r = 0 and from a guess."""
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest
import scipy.sparse

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "bench"))
import siconos_fclib  # noqa: E402


def write_problem(path, guess=None):
    # two points, W = diag(2, 2, 2, 1, 1, 1), mu = 0.5: the first pressed (q_n = -2:
    # r = (1, 0, 0) with u = 0), the second apart (q_n = 3: r = 0, u = (3, 0, 0))
    matrix = scipy.sparse.csc_matrix(np.diag([2.0, 2, 2, 1, 1, 1]))
    with h5py.File(path, "w") as handle:
        local = handle.create_group("fclib_local")
        local["W/m"] = [6]
        local["W/n"] = [6]
        local["W/x"] = matrix.data
        local["W/i"] = matrix.indices
        local["W/p"] = matrix.indptr
        local["vectors/q"] = np.array([-2.0, 0, 0, 3, 0, 0])
        local["vectors/mu"] = np.array([0.5, 0.5])
        if guess is not None:
            handle["guesses/1/r"] = np.asarray(guess, dtype=float)


def test_the_solution_scores_zero_and_no_impulse_its_known_error(tmp_path):
    write_problem(tmp_path / "p.hdf5")
    matrix, q, mu = siconos_fclib.read_problem(tmp_path / "p.hdf5")
    assert siconos_fclib.natural_residual(matrix, q, mu, np.array([1.0, 0, 0, 0, 0, 0])) == pytest.approx(0, abs=1e-15)
    # r = 0: u = q, r - proj(r - u) = proj((2, 0, 0)) at the first point, 0 at the second
    expected = 2 / (1 + np.linalg.norm(q))
    assert siconos_fclib.natural_residual(matrix, q, mu, np.zeros(6)) == pytest.approx(expected)


def test_a_file_that_is_no_problem_is_named(tmp_path):
    with h5py.File(tmp_path / "bare.hdf5", "w") as handle:
        handle["something"] = np.zeros(3)
    with pytest.raises(SystemExit, match="bare.hdf5: not an fclib local problem"):
        siconos_fclib.read_problem(tmp_path / "bare.hdf5")


def test_siconos_finds_the_known_answer(tmp_path):
    numerics = pytest.importorskip("siconos.numerics", reason="Siconos (python3-siconos) is a peer code, not installed")
    write_problem(tmp_path / "p.hdf5")
    matrix, q, mu = siconos_fclib.read_problem(tmp_path / "p.hdf5")
    impulses, info, _, _, _ = siconos_fclib.solve(numerics, matrix, q, mu, "NSN_AC", 1e-12, 50)
    assert info == 0
    assert impulses == pytest.approx([1, 0, 0, 0, 0, 0], abs=1e-9)
    assert siconos_fclib.natural_residual(matrix, q, mu, impulses) < 1e-10


def test_the_guess_is_read_and_its_absence_named(tmp_path):
    write_problem(tmp_path / "with.hdf5", guess=[0.5, 0, 0, 0, 0, 0])
    assert list(siconos_fclib.read_guess(tmp_path / "with.hdf5", 6)) == [0.5, 0, 0, 0, 0, 0]
    with pytest.raises(SystemExit, match="its guess has 6 rows, q 9"):
        siconos_fclib.read_guess(tmp_path / "with.hdf5", 9)
    write_problem(tmp_path / "without.hdf5")
    with pytest.raises(SystemExit, match="without.hdf5: --from-guess, but the file has no guess"):
        siconos_fclib.read_guess(tmp_path / "without.hdf5", 6)


def test_siconos_starts_from_the_guess(tmp_path):
    numerics = pytest.importorskip("siconos.numerics", reason="Siconos (python3-siconos) is a peer code, not installed")
    write_problem(tmp_path / "p.hdf5", guess=[0.9, 0, 0, 0.1, 0, 0])
    matrix, q, mu = siconos_fclib.read_problem(tmp_path / "p.hdf5")
    start = siconos_fclib.read_guess(tmp_path / "p.hdf5", len(q))
    impulses, info, _, _, _ = siconos_fclib.solve(numerics, matrix, q, mu, "NSN_AC", 1e-12, 50, start)
    assert info == 0
    assert impulses == pytest.approx([1, 0, 0, 0, 0, 0], abs=1e-9)
    assert list(start) == [0.9, 0, 0, 0.1, 0, 0]  # the caller's guess is left as it was
