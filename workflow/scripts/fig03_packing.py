"""Figure 3 of the paper: the samples after isotropic compression, rendered in 3-D from
the packing files (walls not shown, box edges drawn), one panel per sample.

The spheres are drawn by an orthographic projection of our own: painter's order by
depth, each sphere its exact projected disc (data units) shaded by a few nested discs
offset towards the light. That renders tens of thousands of spheres in seconds with
correct occlusion, which matplotlib's mplot3d (scatter sizes in points, per-artist
depth sorting) does not. Polyhedra (the packing's /hulls, posed by each particle's
position and orientation) are drawn the same way: particles in painter's order by
the depth of their centres, each its front-facing triangles (a convex body hides its
own back faces exactly), Lambert-shaded by the angle of the face to the light."""
import argparse
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import EllipseCollection, LineCollection, PolyCollection  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from geometry import polyhedron_volume, world_polyhedra  # noqa: E402
from outputs import (add_figure_arguments, figure_arguments, open_polyshear_h5, provenance_of_h5,  # noqa: E402
                     run, sample_arguments, save_figure)

COLOUR = {"S1": np.array([0.62, 0.58, 0.52]), "S2": np.array([0.40, 0.58, 0.80])}
LABEL = {"S1": "S1 (polyhedra)", "S2": "S2 (spheres)"}
LIGHT_2D = np.array([-0.55, 0.65])  # towards the upper left of the picture
LAYERS = 10  # nested discs per sphere
TRIAD = 0.08  # length of the axes triad, over the box's largest side
VECTOR_LIMIT = 40000  # discs above which the PDF's spheres are rasterised


def read_packing(path):
    """Centres (relative to the box's lower corner), diameters, box extent and the
    polyhedra {particle: (world vertices relative to the corner, faces)}."""
    with open_polyshear_h5(path, "packing") as handle:
        try:
            shape = handle["particles/shape"][()]
            position = handle["particles/position"][()]
            diameter = handle["particles/diameter"][()]
            walls = handle["walls/position"][()]
            polyhedra = world_polyhedra(handle)
        except KeyError as error:
            raise SystemExit(f"error: {path}: missing dataset ({error})")
    if len(diameter) == 0:
        raise SystemExit(f"error: {path}: the packing has no particles")
    missing = [k for k in np.flatnonzero(shape != 0) if int(k) not in polyhedra]
    if missing:
        raise SystemExit(f"error: {path}: particle {missing[0]} is a polyhedron without a hull")
    lower, upper = box_of_walls(walls)
    polyhedra = {k: (v - lower, f) for k, (v, f) in polyhedra.items()}
    return position - lower, diameter, upper - lower, polyhedra


def box_of_walls(walls):
    """The box's lower and upper corners from the wall points (x-, x+, y-, y+, z-, z+)."""
    walls = np.asarray(walls, dtype=float)
    lower = np.array([walls[0, 0], walls[2, 1], walls[4, 2]])
    upper = np.array([walls[1, 0], walls[3, 1], walls[5, 2]])
    return lower, upper


def solid_fraction(diameter, extent, polyhedra=None):
    """Volume of the particles (spheres of their diameter, polyhedra of their hull)
    over the volume of the box."""
    polyhedra = polyhedra or {}
    volume = sum(np.pi * d ** 3 / 6 for k, d in enumerate(np.asarray(diameter, float)) if k not in polyhedra)
    volume += sum(polyhedron_volume(v, f) for v, f in polyhedra.values())
    return float(volume / np.prod(extent))


def view_basis(elevation, azimuth):
    """Screen right, screen up and the direction towards the viewer (degrees, as mplot3d)."""
    el, az = np.radians(elevation), np.radians(azimuth)
    towards = np.array([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)])
    right = np.array([-np.sin(az), np.cos(az), 0.0])
    up = np.array([-np.sin(el) * np.cos(az), -np.sin(el) * np.sin(az), np.cos(el)])
    return right, up, towards


def box_edges(extent, towards):
    """The 12 box edges as (start, end, hidden): hidden when both faces beside it face away."""
    corners = [np.array([i, j, k]) for i in (0, 1) for j in (0, 1) for k in (0, 1)]
    edges = []
    for a in corners:
        for axis in range(3):
            if a[axis] == 0:
                b = a.copy()
                b[axis] = 1
                # the two faces through this edge: the other two axes at a's values
                faces = [(other, a[other]) for other in range(3) if other != axis]
                facing = [(1 if side else -1) * towards[other] > 1e-12 for other, side in faces]
                edges.append((a * extent, b * extent, not any(facing)))
    return edges


def polyhedron_polygons(position, polyhedra, colour, right, up, towards):
    """The front faces of every polyhedron, far particles first, as screen polygons and
    their Lambert-shaded colours."""
    light = -0.55 * right + 0.65 * up + 0.9 * towards
    light /= np.linalg.norm(light)
    polygons, colours = [], []
    for particle in sorted(polyhedra, key=lambda k: position[k] @ towards):
        vertices, faces = polyhedra[particle]
        corners = vertices[faces]  # [F, 3, 3]
        normal = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
        normal /= np.linalg.norm(normal, axis=1, keepdims=True)
        front = normal @ towards > 0
        shade = 0.35 + 0.65 * np.clip(normal[front] @ light, 0, 1)
        screen = np.stack([corners[front] @ right, corners[front] @ up], axis=-1)
        polygons.extend(screen)
        colours.extend(np.clip(shade[:, None] * colour[None, :] * 1.25, 0, 1))
    return polygons, colours


def draw_packing(axes, position, diameter, extent, colour, elevation=18.0, azimuth=-58.0, polyhedra=None):
    polyhedra = polyhedra or {}
    right, up, towards = view_basis(elevation, azimuth)
    if polyhedra:
        spheres = np.array([k not in polyhedra for k in range(len(diameter))])
        position, diameter = position[spheres], diameter[spheres]
    screen = np.column_stack([position @ right, position @ up])
    order = np.argsort(position @ towards)  # farthest first
    radius = diameter[order] / 2
    centre = screen[order]

    # nested discs, sphere by sphere: scale, offset towards the light, brightness
    steps = np.arange(LAYERS) / (LAYERS - 1)
    scale = 1.0 - 0.82 * steps
    shift = 0.42 * (1.0 - scale)
    brightness = 0.42 + 0.58 * steps ** 0.9
    light = LIGHT_2D / np.linalg.norm(LIGHT_2D)
    offsets = (centre[:, None, :] + (radius[:, None] * shift[None, :])[:, :, None] * light).reshape(-1, 2)
    sizes = (2 * radius[:, None] * scale[None, :]).reshape(-1)
    colours = np.clip(brightness[:, None] * colour[None, :] + 0.35 * np.maximum(steps - 0.6, 0)[:, None], 0, 1)
    faces = np.tile(np.column_stack([colours, np.ones(LAYERS)]), (len(radius), 1))
    edges = np.tile(np.array([[0.1, 0.1, 0.15, 0.55]] + [[0, 0, 0, 0]] * (LAYERS - 1)), (len(radius), 1))
    widths = np.tile(np.array([0.25] + [0.0] * (LAYERS - 1)), len(radius))

    for start, end, hidden in box_edges(extent, towards):
        if hidden:
            axes.plot(*np.column_stack([[start @ right, start @ up], [end @ right, end @ up]]),
                      color="0.55", linewidth=0.6, linestyle=(0, (3, 2)), zorder=1)
    spheres = EllipseCollection(sizes, sizes, np.zeros_like(sizes), units="xy", offsets=offsets,
                                offset_transform=axes.transData, facecolors=faces, edgecolors=edges,
                                linewidths=widths, zorder=2)
    spheres.set_rasterized(len(sizes) > VECTOR_LIMIT)
    axes.add_collection(spheres)
    if polyhedra:
        full_position = {k: v.mean(axis=0) for k, (v, _) in polyhedra.items()}
        polygons, shades = polyhedron_polygons(full_position, polyhedra, colour, right, up, towards)
        faces_drawn = PolyCollection(polygons, facecolors=shades, edgecolors=(0.1, 0.1, 0.15, 0.35),
                                     linewidths=0.15, zorder=2)
        faces_drawn.set_rasterized(len(polygons) > 10 * VECTOR_LIMIT)
        axes.add_collection(faces_drawn)
    visible = [np.array([[s @ right, s @ up], [e @ right, e @ up]]) for s, e, hidden in box_edges(extent, towards)
               if not hidden]
    axes.add_collection(LineCollection(visible, colors="0.15", linewidths=0.8, zorder=3))

    low, high = panel_limits(extent, elevation, azimuth)
    axes.set_xlim(low[0], high[0])
    axes.set_ylim(low[1], high[1])
    axes.set_aspect("equal")
    axes.set_axis_off()
    draw_triad(axes, right, up, low + TRIAD * np.array([0.25, 0.2]) * extent.max(), TRIAD * extent.max())


def panel_limits(extent, elevation=18.0, azimuth=-58.0):
    """The panel's lower-left and upper-right corners: the projected box, a margin and,
    below it, room for the axes triad."""
    right, up, _ = view_basis(elevation, azimuth)
    corners = np.array([[i, j, k] for i in (0, 1) for j in (0, 1) for k in (0, 1)]) * extent
    projected = np.column_stack([corners @ right, corners @ up])
    low, high = projected.min(axis=0), projected.max(axis=0)
    margin = 0.03 * (high - low).max()
    return low - [margin, margin + 1.3 * TRIAD * extent.max()], high + margin


def draw_triad(axes, right, up, origin, length):
    """Small x, y, z arrows at the lower-left corner of the panel."""
    for name, axis in zip("xyz", np.eye(3)):
        tip = np.array([axis @ right, axis @ up]) * length
        axes.annotate("", xy=origin + tip, xytext=origin,
                      arrowprops=dict(arrowstyle="-|>", linewidth=0.7, color="0.2", shrinkA=0, shrinkB=0))
        axes.text(*(origin + 1.3 * tip), name, fontsize=6, ha="center", va="center", color="0.2")


def packing_figure(samples):
    columns = len(samples)
    spans = [np.subtract(*panel_limits(sample[2])[::-1]) for sample in samples.values()]
    ratio = max(span[1] / span[0] for span in spans)
    figure, panels = plt.subplots(1, columns, figsize=(2.6 * columns, 0.45 + 2.6 * ratio), squeeze=False)
    for axes, (name, (position, diameter, extent, polyhedra)) in zip(panels[0], samples.items()):
        draw_packing(axes, position, diameter, extent, COLOUR.get(name, COLOUR["S1"]), polyhedra=polyhedra)
        axes.set_title(f"{LABEL.get(name, name)}\nN = {len(diameter)},"
                       f" $\\rho$ = {solid_fraction(diameter, extent, polyhedra):.3f}", fontsize=8)
    figure.tight_layout()
    return figure


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--sample", nargs=2, action="append", metavar=("NAME", "PACKING_H5"), required=True,
                        help="a sample's name (S1, S2) and its compressed packing; repeatable")
    add_figure_arguments(parser)
    args = parser.parse_args(argv)
    samples = {name: read_packing(path) for name, path in args.sample}
    provenance = {name: provenance_of_h5(path).get("git_commit", "") for name, path in args.sample}
    save_figure(packing_figure(samples), args.output, {"git_commit": provenance}, args.dpi)


def from_snakemake(rule):
    return sample_arguments(rule) + figure_arguments(rule)


if __name__ == "__main__":
    run(main, from_snakemake, globals())
