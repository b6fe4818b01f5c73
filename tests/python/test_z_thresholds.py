"""bench/z_thresholds.py on a snapshot built by hand: z as protocol::coordination counts
it at t = 0, a pair dropped (and its particle made a rattler) once its force is below
the threshold, a pair's points counted once, and bad input named."""
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "bench"))
import z_thresholds  # noqa: E402


def write_shear(path, target_strain=0.25):
    # 4 particles (0..3), a wall (-1). Pairs: (0,1) two points, one loaded; (1,2) loaded;
    # (2,3) barely (1e-9); walls on 0, 3 and 2. At t = 0: 3 particle pairs over 4
    # non-rattlers, z = 1.5. Above 1e-6 of the mean: (2,3) drops, 3 keeps one
    # contact and rattles: 2 pairs over 3, z = 4/3.
    a = np.array([0, 0, 1, 2, -1, -1, 2])
    b = np.array([1, 1, 2, 3, 0, 3, -1])
    normal = np.array([1.0, 0.0, 1.0, 1e-9, 1.0, 1.0, 1.0])
    with h5py.File(path, "w") as handle:
        group = handle.create_group("snapshots/000")
        group.attrs["target_strain"] = target_strain
        group.create_group("particles").attrs["count"] = 4
        group["contacts/body_a"] = a
        group["contacts/body_b"] = b
        group["contacts/impulse"] = np.stack([normal, np.zeros(7), np.zeros(7)], axis=1)


def test_z_counts_pairs_once_and_drops_forces_below_the_threshold(tmp_path):
    write_shear(tmp_path / "s.h5")
    zs = z_thresholds.snapshot_zs(tmp_path / "s.h5", [0, 1e-6], (0.2, 0.3))
    assert zs.shape == (1, 2)
    assert zs[0] == pytest.approx([1.5, 4 / 3])


def test_snapshots_outside_the_window_and_bad_files_are_named(tmp_path):
    write_shear(tmp_path / "early.h5", target_strain=0.05)
    with pytest.raises(SystemExit, match="no snapshot with a target strain in 0.2..0.3"):
        z_thresholds.snapshot_zs(tmp_path / "early.h5", [0], (0.2, 0.3))
    with h5py.File(tmp_path / "bare.h5", "w") as handle:
        handle["something"] = np.zeros(3)
    with pytest.raises(SystemExit, match="bare.h5: not a shear file with snapshots"):
        z_thresholds.snapshot_zs(tmp_path / "bare.h5", [0], (0.2, 0.3))
