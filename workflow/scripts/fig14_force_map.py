"""Figure 14 of the paper: force maps at the last snapshot of the shear, one panel per
sample. Each particle-particle contact is a branch segment (centre to centre) of width
proportional to its normal force f_n (the pair's contact points summed), drawn for the
particles whose centres lie in a vertical slab about the box's mid-plane y = const and
projected on x-z, the compression axis z vertical. Strong contacts (f_n > <f_n>, the
mean over every force-bearing pair of the sample) dark, weak ones light."""
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import EllipseCollection, LineCollection  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from force_maps import box_frame, force_map_main  # noqa: E402
from outputs import figure_arguments, open_polyshear_h5, run, sample_arguments, snapshot_index  # noqa: E402

LABEL = {"S1": "S1 (polyhedra)", "S2": "S2 (spheres)"}
STRONG, WEAK = "0.05", "0.68"
WIDEST = 0.5  # the strongest segment's width, in mean diameters
OUTLINE = "0.87"  # the slab's particles, faintly


def pair_normal_forces(body_a, body_b, normal, force):
    """The particle-particle pairs of a contact list and their normal forces.

    f_n of a point is force . normal (force on b, normal from a to b: positive in
    compression, whichever way round the pair is listed); the points of one pair are
    summed. Contacts with a wall (a negative body) are left out. Returns the pairs as
    an [M, 2] array (smaller index first, sorted) and f_n [M]."""
    body_a, body_b = np.asarray(body_a, dtype=np.int64), np.asarray(body_b, dtype=np.int64)
    point_fn = np.einsum("ij,ij->i", np.asarray(force, dtype=float).reshape(-1, 3),
                         np.asarray(normal, dtype=float).reshape(-1, 3))
    keep = (body_a >= 0) & (body_b >= 0)
    ends = np.sort(np.column_stack([body_a[keep], body_b[keep]]), axis=1)
    if len(ends) == 0:
        return np.zeros((0, 2), dtype=np.int64), np.zeros(0)
    pairs, which = np.unique(ends, axis=0, return_inverse=True)
    fn = np.zeros(len(pairs))
    np.add.at(fn, which.reshape(-1), point_fn[keep])
    return pairs, fn


def slab_mask(position, centre, half_width, axis=1):
    """The particles whose centres lie within half_width of the plane
    position[axis] = centre."""
    return np.abs(np.asarray(position, dtype=float)[:, axis] - centre) <= half_width


def read_last_snapshot(path, snapshot=-1):
    with open_polyshear_h5(path, "shear") as handle:
        index = snapshot_index(handle, path, snapshot)
        try:
            state = handle[f"snapshots/{index:03d}"]
            contacts = state["contacts"]
            data = dict(
                position=state["particles/position"][()],
                diameter=state["particles/diameter"][()],
                walls=state["walls/position"][()],
                body_a=contacts["body_a"][()], body_b=contacts["body_b"][()],
                normal=contacts["normal"][()], force=contacts["force"][()],
                vertical_strain=float(state.attrs.get("vertical_strain", np.nan)),
            )
        except KeyError as error:
            raise SystemExit(f"error: {path}: snapshot {index:03d} lacks a dataset ({error})")
    if len(data["diameter"]) == 0:
        raise SystemExit(f"error: {path}: snapshot {index:03d} has no particles")
    return data


def draw_force_map(axes, data, half_width_in_d):
    position, extent, d = box_frame(data)  # in mean diameters from the lower corner
    pairs, fn = pair_normal_forces(data["body_a"], data["body_b"], data["normal"], data["force"])
    bearing = fn > 0
    mean = fn[bearing].mean() if bearing.any() else 0.0
    inside = slab_mask(position, extent[1] / 2, half_width_in_d)
    shown = bearing & inside[pairs[:, 0]] & inside[pairs[:, 1]] if len(pairs) else bearing

    size = np.asarray(data["diameter"])[inside] / d
    axes.add_collection(EllipseCollection(size, size, np.zeros_like(size), units="xy",
                                          offsets=position[inside][:, [0, 2]], offset_transform=axes.transData,
                                          facecolors="none", edgecolors=OUTLINE, linewidths=0.4, zorder=1))
    axes.set_xlim(0, extent[0])
    axes.set_ylim(0, extent[2])
    axes.set_aspect("equal")
    axes.set_xlabel(r"$x/\langle d\rangle$")
    axes.set_ylabel(r"$z/\langle d\rangle$")
    axes.tick_params(labelsize=7)
    return pairs[shown], fn[shown], fn[bearing].max() if bearing.any() else 0.0, mean, position, inside


def add_segments(axes, pairs, fn, largest, mean, position):
    """The branch segments, width in points from the axes' scale (set after the layout)."""
    if len(pairs) == 0 or largest <= 0:
        return
    figure = axes.figure
    axes.apply_aspect()
    width_in_points = axes.get_position().width * figure.get_figwidth() * 72
    points_per_d = width_in_points / np.diff(axes.get_xlim())[0]
    widths = np.maximum(WIDEST * points_per_d * fn / largest, 0.15)
    ends = position[pairs][:, :, [0, 2]]
    for strong, colour, zorder in ((False, WEAK, 2), (True, STRONG, 3)):
        pick = (fn > mean) == strong
        axes.add_collection(LineCollection(ends[pick], linewidths=widths[pick], colors=colour,
                                           capstyle="round", zorder=zorder))


def force_map_figure(samples, half_width_in_d):
    columns = len(samples)
    ratios = [float((s["walls"][5, 2] - s["walls"][4, 2]) / (s["walls"][1, 0] - s["walls"][0, 0]))
              for s in samples.values()]
    figure, panels = plt.subplots(1, columns, figsize=(2.4 * columns + 0.4, 1.0 + 2.0 * max(ratios)),
                                  squeeze=False)
    drawn = []
    for axes, (name, data) in zip(panels[0], samples.items()):
        pairs, fn, largest, mean, position, inside = draw_force_map(axes, data, half_width_in_d)
        axes.set_title(f"{LABEL.get(name, name)}, $\\Delta H/H_0$ = {data['vertical_strain']:.3g}\n"
                       f"{inside.sum()} particles, {len(pairs)} contacts in the slab", fontsize=7)
        drawn.append((axes, pairs, fn, largest, mean, position))
    handles = [Line2D([], [], color=STRONG, linewidth=2, label=r"$f_n > \langle f_n\rangle$"),
               Line2D([], [], color=WEAK, linewidth=1, label=r"$f_n \leq \langle f_n\rangle$")]
    figure.legend(handles=handles, loc="lower center", ncol=2, fontsize=7, frameon=False,
                  title=f"width $\\propto f_n$; slab $|y - y_{{mid}}| \\leq {half_width_in_d:g}\\,\\langle d\\rangle$",
                  title_fontsize=7)
    figure.tight_layout(rect=(0, 0.07, 1, 1))
    for axes, *rest in drawn:
        add_segments(axes, *rest)
    return figure


def main(argv=None):
    force_map_main(argv, __doc__, "S1, S2", read_last_snapshot, force_map_figure)


def from_snakemake(rule):
    return sample_arguments(rule) + figure_arguments(rule)


if __name__ == "__main__":
    run(main, from_snakemake, globals())
