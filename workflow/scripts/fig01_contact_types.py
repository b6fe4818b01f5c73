"""Figure 1 of the paper: the types of contact between two polyhedra, rendered from
real contacts of the simulation. For each class, simple (1 point: vertex-face,
edge-edge, ...), double (2 points: edge-face) and triple (face-face), the pair of the
snapshot that carries the largest normal force is drawn in 3-D: the two polyhedra
(convex hulls of their vertices, world coordinates, from `polyshear export FILE
--vertices V.csv`: columns particle,x,y,z), the contact points of the pair (the
snapshot's `contacts/point`) and the contact normal. A class without any contact in
the snapshot gets a panel saying so. The view centres on the contact and looks
obliquely at the contact plane."""
import argparse
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402
from scipy.spatial import ConvexHull  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from outputs import (add_figure_arguments, figure_arguments, open_polyshear_h5, provenance_of_h5,  # noqa: E402
                     read_table, run, save_figure, snapshot_index)

VERTICES = ["particle", "x", "y", "z"]
CLASS_NAME = {1: "simple", 2: "double", 3: "triple"}
FACE = ("#d9a066", "#8fb3d9")


def read_contacts(path, snapshot=-1):
    """The contact points of one snapshot: body_a, body_b, type, point, normal, force."""
    with open_polyshear_h5(path, "shear") as handle:
        index = snapshot_index(handle, path, snapshot)
        contacts = handle[f"snapshots/{index:03d}/contacts"]
        if "type" not in contacts:
            raise SystemExit(f"error: {path}: snapshot {index:03d} has no contacts/type")
        return {key: contacts[key][()] for key in ("body_a", "body_b", "type", "point", "normal", "force")}


def read_vertices(path):
    table = read_table(path, VERTICES, "vertices")
    return {int(particle): rows[["x", "y", "z"]].to_numpy(float) for particle, rows in table.groupby("particle")}


def strongest_pair_of_each_class(contacts):
    """{class: (a, b, rows)} for the particle pair of each class with the largest summed
    normal force; rows are the indices of its contact points."""
    a, b = np.asarray(contacts["body_a"]), np.asarray(contacts["body_b"])
    kind = np.asarray(contacts["type"])
    fn = np.einsum("ij,ij->i", np.asarray(contacts["force"], float).reshape(-1, 3),
                   np.asarray(contacts["normal"], float).reshape(-1, 3))
    chosen = {}
    particles = (a >= 0) & (b >= 0)
    keys = {}
    for row in np.flatnonzero(particles):
        keys.setdefault((int(a[row]), int(b[row])), []).append(row)
    best = {}
    for (i, j), rows in keys.items():
        total = fn[rows].sum()
        k = int(kind[rows[0]])
        if total > 0 and (k not in best or total > best[k]):
            best[k] = total
            chosen[k] = (i, j, rows)
    return chosen


def draw_pair(axes, vertices, contacts, pair, title):
    i, j, rows = pair
    points = np.asarray(contacts["point"], float)[rows]
    normal = np.asarray(contacts["normal"], float)[rows[0]]
    centre = points.mean(axis=0)
    reach = 0.0
    for body, colour in zip((i, j), FACE):
        if body not in vertices:
            raise SystemExit(f"error: no vertices for particle {body} (the vertices table and the shear "
                             "snapshot do not match)")
        corners = vertices[body]
        hull = ConvexHull(corners)
        faces = [corners[simplex] for simplex in hull.simplices]
        axes.add_collection3d(Poly3DCollection(faces, facecolors=colour, edgecolors="0.25", linewidths=0.3,
                                               alpha=0.3))
        reach = max(reach, np.linalg.norm(corners - centre, axis=1).max())
    axes.scatter(*points.T, color="crimson", s=30, depthshade=False, zorder=5, edgecolors="k", linewidths=0.4)
    axes.quiver(*centre, *(0.5 * reach * normal), color="k", linewidth=1.2)
    for axis, set_limits in enumerate((axes.set_xlim, axes.set_ylim, axes.set_zlim)):
        set_limits(centre[axis] - reach, centre[axis] + reach)
    # look obliquely at the contact plane (60 degrees round from the normal, from above),
    # so that the normal lies across the picture and the contact points show through
    elevation = 25.0
    azimuth = np.degrees(np.arctan2(normal[1], normal[0])) + 60
    axes.view_init(elev=elevation, azim=azimuth)
    axes.set_box_aspect((1, 1, 1), zoom=1.6)
    axes.set_axis_off()
    axes.set_title(title, fontsize=8)


def contact_types_figure(contacts, vertices):
    chosen = strongest_pair_of_each_class(contacts)
    figure = plt.figure(figsize=(8.4, 3.2))
    for column, k in enumerate((1, 2, 3)):
        axes = figure.add_subplot(1, 3, column + 1, projection="3d")
        if k in chosen:
            i, j, rows = chosen[k]
            draw_pair(axes, vertices, contacts, chosen[k],
                      f"{CLASS_NAME[k]} ({len(rows)} point{'s' if len(rows) > 1 else ''}): particles {i}, {j}")
        else:
            axes.set_axis_off()
            axes.set_title(f"{CLASS_NAME[k]}: no such contact in this snapshot", fontsize=8)
    figure.tight_layout()
    return figure


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--shear", required=True, help="the polyhedra sample's shear file (contacts with their type)")
    parser.add_argument("--vertices", required=True,
                        help="the particles' world vertices at the same snapshot (CSV particle,x,y,z)")
    parser.add_argument("--snapshot", type=int, default=-1, help="snapshot index (default -1: the last)")
    add_figure_arguments(parser)
    args = parser.parse_args(argv)
    contacts = read_contacts(args.shear, args.snapshot)
    vertices = read_vertices(args.vertices)
    provenance = {"git_commit": provenance_of_h5(args.shear).get("git_commit", ""), "vertices": args.vertices}
    save_figure(contact_types_figure(contacts, vertices), args.output, provenance, args.dpi)


def from_snakemake(rule):
    return ["--shear", rule.input.shear[0], "--vertices", rule.input.vertices[0]] + figure_arguments(rule)


if __name__ == "__main__":
    run(main, from_snakemake, globals())
