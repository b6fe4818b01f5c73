#!/usr/bin/python3
"""The coordination number z of a shear's snapshots counting only the forces above a
threshold: whether a z difference between two solvers lies in negligible forces.

  bench/z_thresholds.py SHEAR.h5 [...] [--thresholds 0 1e-6 1e-4 1e-3 1e-2 1e-1]
                        [--window 0.2 0.3]

z as protocol::coordination defines it (force-bearing particle pairs, a pair's points
counted once, over the particles that are not rattlers; a rattler has fewer than two
force-bearing contacts, walls included), except that a pair bears only where one of its
points has r_n > t <r_n>, <r_n> the mean over the snapshot's points with r_n > 0
(t = 0: r_n > 0, the study's z). Prints one CSV row per file and threshold: the mean
over the snapshots whose target strain (--snapshots) lies in the window, and how many there were.
Run with /usr/bin/python3 (Debian's h5py, numpy).
"""
import argparse
import sys

import h5py
import numpy as np


def z_above(body_a, body_b, normal_impulse, particles, threshold):
    """z of one snapshot's contacts (walls have negative ids) at threshold t."""
    loaded = normal_impulse > 0
    if not loaded.any():
        return 0.0
    bears = normal_impulse > threshold * normal_impulse[loaded].mean() if threshold > 0 else loaded
    pairs = {(int(a), int(b)) for a, b in zip(body_a[bears], body_b[bears])}
    contacts = np.zeros(particles, dtype=int)
    particle_pairs = 0
    for a, b in pairs:
        for body in (a, b):
            if 0 <= body < particles:
                contacts[body] += 1
        particle_pairs += 0 <= a < particles and 0 <= b < particles
    active = int((contacts >= 2).sum())
    return 2.0 * particle_pairs / active if active else 0.0


def snapshot_zs(path, thresholds, window):
    """[snapshots in the window] x [thresholds] array of z."""
    try:
        with h5py.File(path, "r") as handle:
            rows = []
            for key in sorted(handle["snapshots"].keys()):
                group = handle["snapshots"][key]
                if not window[0] <= float(group.attrs["target_strain"]) <= window[1]:
                    continue
                contacts = group["contacts"]
                particles = int(group["particles"].attrs["count"])
                a, b = contacts["body_a"][()], contacts["body_b"][()]
                normal = contacts["impulse"][()][:, 0]
                rows.append([z_above(a, b, normal, particles, t) for t in thresholds])
    except (OSError, KeyError) as error:
        raise SystemExit(f"z_thresholds: {path}: not a shear file with snapshots ({error})")
    if not rows:
        raise SystemExit(f"z_thresholds: {path}: no snapshot with a target strain in {window[0]}..{window[1]}")
    return np.array(rows)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("shears", nargs="+", help="shear files (polyshear shear -o) with snapshots")
    parser.add_argument("--thresholds", type=float, nargs="+", default=[0, 1e-6, 1e-4, 1e-3, 1e-2, 1e-1],
                        help="fractions t of the mean positive normal impulse (default 0 1e-6 1e-4 1e-3 1e-2 1e-1)")
    parser.add_argument("--window", type=float, nargs=2, default=[0.2, 0.3],
                        help="window of the snapshots' target strains averaged (default 0.2 0.3)")
    args = parser.parse_args(argv)
    if any(t < 0 for t in args.thresholds):
        parser.error("--thresholds: fractions must be >= 0")
    print("file,threshold,z,snapshots")
    for path in args.shears:
        zs = snapshot_zs(path, args.thresholds, args.window)
        for t, z in zip(args.thresholds, zs.mean(axis=0)):
            print(f"{path},{t:g},{z:.4f},{len(zs)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
