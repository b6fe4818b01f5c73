"""What the force-map figures (14 and 19) share: the box frame in mean diameters and
the command line."""
import argparse

import numpy as np

from outputs import add_figure_arguments, provenance_of_h5, save_figure


def box_frame(data):
    """The particles' centres from the box's lower corner and the box's extent, both in
    mean diameters, and the mean diameter, from a snapshot's walls, positions and
    diameters (walls: the positions of the x-, x+, y-, y+, z-, z+ walls)."""
    walls = np.asarray(data["walls"], dtype=float)
    lower = np.array([walls[0, 0], walls[2, 1], walls[4, 2]])
    upper = np.array([walls[1, 0], walls[3, 1], walls[5, 2]])
    d = float(np.mean(data["diameter"]))
    position = (np.asarray(data["position"]) - lower) / d
    extent = (upper - lower) / d
    return position, extent, d


def force_map_main(argv, description, sample_names, read_snapshot, make_figure):
    """The command line of a force-map figure: --sample NAME SHEAR_H5 (repeatable),
    --snapshot, --slab, --dpi and --output; each sample's snapshot is read with
    read_snapshot(path, snapshot) and the figure drawn by make_figure(samples, slab)."""
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--sample", nargs=2, action="append", metavar=("NAME", "SHEAR_H5"), required=True,
                        help=f"a sample's name ({sample_names}) and its shear file; repeatable")
    parser.add_argument("--snapshot", type=int, default=-1, help="snapshot index (default -1: the last)")
    parser.add_argument("--slab", type=float, default=1.0,
                        help="half-thickness of the slab about the mid-plane, in mean diameters")
    add_figure_arguments(parser)
    args = parser.parse_args(argv)
    if args.slab <= 0:
        parser.error("--slab must be > 0")
    samples = {name: read_snapshot(path, args.snapshot) for name, path in args.sample}
    provenance = {name: provenance_of_h5(path).get("git_commit", "") for name, path in args.sample}
    save_figure(make_figure(samples, args.slab), args.output, {"git_commit": provenance}, args.dpi)
