"""Figure 2: a gallery of library grains, shaded in 3-D, from the shape library file."""
import argparse
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Line3DCollection, Poly3DCollection  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from outputs import (add_figure_arguments, figure_arguments, open_polyshear_h5, provenance_of_h5,  # noqa: E402
                     run, save_figure)

LIGHT = np.array([0.4, -0.5, 0.77])
BASE_COLOUR = np.array([0.62, 0.58, 0.52])  # ballast grey
FACET_ANGLE_DEG = 5  # triangles whose normals differ by less are one facet (LMGC90's topology angle)


def read_library(path):
    provenance = provenance_of_h5(path)
    with open_polyshear_h5(path, "shape-library") as handle:
        group = handle["shapes"]
        vertices, faces = group["vertices"][()], group["faces"][()]
        vertex_offset, face_offset = group["vertex_offset"][()], group["face_offset"][()]
    shapes = [
        (vertices[vertex_offset[i]:vertex_offset[i + 1]], faces[face_offset[i]:face_offset[i + 1]])
        for i in range(len(vertex_offset) - 1)
    ]
    return shapes, provenance


def shaded_colours(triangles):
    """Lambert shading of each face for a fixed light, plus an ambient term."""
    normals = np.cross(triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0])
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    light = LIGHT / np.linalg.norm(LIGHT)
    intensity = 0.35 + 0.65 * np.clip(normals @ light, 0, 1)
    return np.clip(intensity[:, None] * BASE_COLOUR, 0, 1)


def facet_edges(vertices, faces, angle_deg=FACET_ANGLE_DEG):
    """The edges between facets: those whose two triangles' normals differ by angle_deg or more."""
    triangles = vertices[faces]
    normals = np.cross(triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0])
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    sides = {}
    for face, (a, b, c) in enumerate(faces):
        for edge in ((a, b), (b, c), (c, a)):
            sides.setdefault(tuple(sorted(edge)), []).append(face)
    threshold = np.cos(np.radians(angle_deg))
    return [edge for edge, (f, g) in sides.items() if normals[f] @ normals[g] < threshold]


def draw_grain(axes, vertices, faces):
    # shaded triangles without their own outlines, and the edges between facets drawn:
    # a cut grain's flat facets read as facets, not as their triangulation
    triangles = vertices[faces]
    axes.add_collection3d(Poly3DCollection(triangles, facecolors=shaded_colours(triangles), edgecolors="none"))
    edges = [vertices[list(edge)] for edge in facet_edges(vertices, faces)]
    axes.add_collection3d(Line3DCollection(edges, colors=[(0.15, 0.15, 0.15, 0.8)], linewidths=0.4))
    axes.set_xlim(-0.5, 0.5)
    axes.set_ylim(-0.5, 0.5)
    axes.set_zlim(-0.5, 0.5)
    axes.set_box_aspect((1, 1, 1))
    axes.view_init(elev=25, azim=-60)
    axes.set_axis_off()
    axes.set_title(f"{len(vertices)} vertices, {len(faces)} faces", fontsize=7)


def gallery(shapes, count):
    picks = np.unique(np.linspace(0, len(shapes) - 1, min(count, len(shapes))).astype(int))
    columns = min(4, len(picks))
    rows = int(np.ceil(len(picks) / columns))
    figure = plt.figure(figsize=(2.0 * columns, 2.0 * rows))
    for slot, index in enumerate(picks):
        axes = figure.add_subplot(rows, columns, slot + 1, projection="3d")
        draw_grain(axes, *shapes[index])
    figure.suptitle("Examples of generated polyhedra (d = 1)", fontsize=9)
    figure.tight_layout()
    return figure


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("library", help="shape library (HDF5) written by `polyshear shapes`")
    parser.add_argument("--count", type=int, default=12, help="grains to show")
    add_figure_arguments(parser)
    args = parser.parse_args(argv)
    if args.count < 1:
        parser.error("--count must be >= 1")
    shapes, provenance = read_library(args.library)
    figure = gallery(shapes, args.count)
    save_figure(figure, args.output, provenance, args.dpi)


def from_snakemake(rule):
    return [rule.input[0], "--count", rule.params.grains, *figure_arguments(rule)]


if __name__ == "__main__":
    run(main, from_snakemake, globals())
