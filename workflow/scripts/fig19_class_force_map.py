"""Figure 19 of the paper: the map of contact forces coloured by contact class, at the
last snapshot of the shear (the paper's is at eps_q = 0.4). As in figure 14, each
force-bearing particle-particle pair is a branch segment between the two centres,
of width proportional to its normal force f_n (the pair's points summed), for the
particles whose centres lie in a slab about the box's mid-plane y = const, projected
on x-z with the compression axis z vertical. Simple contacts red, double green,
triple blue (the paper's colours); the class is the snapshot's `contacts/type`."""
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from fig14_force_map import LABEL, WIDEST, slab_mask  # noqa: E402
from force_maps import box_frame, force_map_main  # noqa: E402
from outputs import figure_arguments, open_polyshear_h5, run, sample_arguments, snapshot_index  # noqa: E402

CLASS_COLOUR = {1: "tab:red", 2: "tab:green", 3: "tab:blue"}
CLASS_NAME = {1: "simple", 2: "double", 3: "triple"}


def pair_forces_by_class(body_a, body_b, normal, force, kind):
    """The particle-particle pairs, their normal forces (points summed, force . normal)
    and their class (the type of their points). Walls (negative bodies) are left out.
    Returns pairs [M, 2] (smaller index first, sorted), f_n [M] and class [M]."""
    body_a, body_b = np.asarray(body_a, dtype=np.int64), np.asarray(body_b, dtype=np.int64)
    kind = np.asarray(kind, dtype=np.int64)
    point_fn = np.einsum("ij,ij->i", np.asarray(force, float).reshape(-1, 3), np.asarray(normal, float).reshape(-1, 3))
    keep = (body_a >= 0) & (body_b >= 0)
    ends = np.sort(np.column_stack([body_a[keep], body_b[keep]]), axis=1)
    if len(ends) == 0:
        return np.zeros((0, 2), dtype=np.int64), np.zeros(0), np.zeros(0, dtype=np.int64)
    pairs, which = np.unique(ends, axis=0, return_inverse=True)
    which = which.reshape(-1)
    fn = np.zeros(len(pairs))
    np.add.at(fn, which, point_fn[keep])
    classes = np.zeros(len(pairs), dtype=np.int64)
    np.maximum.at(classes, which, kind[keep])
    return pairs, fn, classes


def read_snapshot(path, snapshot=-1):
    with open_polyshear_h5(path, "shear") as handle:
        index = snapshot_index(handle, path, snapshot)
        try:
            state = handle[f"snapshots/{index:03d}"]
            contacts = state["contacts"]
            points = len(contacts["body_a"])
            kind = contacts["type"][()] if "type" in contacts else np.ones(points, dtype=np.int64)
            data = dict(position=state["particles/position"][()], diameter=state["particles/diameter"][()],
                        walls=state["walls/position"][()], body_a=contacts["body_a"][()],
                        body_b=contacts["body_b"][()], normal=contacts["normal"][()], force=contacts["force"][()],
                        kind=kind, vertical_strain=float(state.attrs.get("vertical_strain", np.nan)))
        except KeyError as error:
            raise SystemExit(f"error: {path}: snapshot {index:03d} lacks a dataset ({error})")
    if len(data["diameter"]) == 0:
        raise SystemExit(f"error: {path}: snapshot {index:03d} has no particles")
    return data


def prepare(data, half_width_in_d):
    position, extent, _ = box_frame(data)
    pairs, fn, classes = pair_forces_by_class(data["body_a"], data["body_b"], data["normal"], data["force"],
                                              data["kind"])
    bearing = fn > 0
    inside = slab_mask(position, extent[1] / 2, half_width_in_d)
    shown = bearing & inside[pairs[:, 0]] & inside[pairs[:, 1]] if len(pairs) else bearing
    largest = fn[bearing].max() if bearing.any() else 0.0
    return dict(position=position, extent=extent, pairs=pairs[shown], fn=fn[shown], classes=classes[shown],
                largest=largest, inside=inside)


def class_force_map_figure(samples, half_width_in_d):
    prepared = {name: prepare(data, half_width_in_d) for name, data in samples.items()}
    ratio = max(p["extent"][2] / p["extent"][0] for p in prepared.values())
    figure, panels = plt.subplots(1, len(samples), figsize=(2.4 * len(samples) + 0.4, 1.0 + 2.0 * ratio),
                                  squeeze=False)
    for axes, (name, p) in zip(panels[0], prepared.items()):
        axes.set_xlim(0, p["extent"][0])
        axes.set_ylim(0, p["extent"][2])
        axes.set_aspect("equal")
        axes.set_xlabel(r"$x/\langle d\rangle$")
        axes.set_ylabel(r"$z/\langle d\rangle$")
        axes.tick_params(labelsize=7)
        counts = ", ".join(f"{(p['classes'] == k).sum()} {CLASS_NAME[k][0]}" for k in (1, 2, 3))
        axes.set_title(f"{LABEL.get(name, name)}, $\\Delta H/H_0$ = {samples[name]['vertical_strain']:.3g}\n"
                       f"{p['inside'].sum()} particles; {counts}", fontsize=7)
    handles = [Line2D([], [], color=CLASS_COLOUR[k], linewidth=2, label=CLASS_NAME[k]) for k in (1, 2, 3)]
    figure.legend(handles=handles, loc="lower center", ncol=3, fontsize=7, frameon=False,
                  title=f"width $\\propto f_n$; slab $|y - y_{{mid}}| \\leq {half_width_in_d:g}\\,\\langle d\\rangle$",
                  title_fontsize=7)
    figure.tight_layout(rect=(0, 0.08, 1, 1))
    for axes, p in zip(panels[0], prepared.values()):
        if len(p["pairs"]) == 0 or p["largest"] <= 0:
            continue
        axes.apply_aspect()
        points_per_d = axes.get_position().width * figure.get_figwidth() * 72 / np.diff(axes.get_xlim())[0]
        widths = np.maximum(WIDEST * points_per_d * p["fn"] / p["largest"], 0.15)
        ends = p["position"][p["pairs"]][:, :, [0, 2]]
        order = np.argsort(p["fn"])  # strong segments on top
        axes.add_collection(LineCollection(ends[order], linewidths=widths[order],
                                           colors=[CLASS_COLOUR.get(int(k), "0.5") for k in p["classes"][order]],
                                           capstyle="round", zorder=2))
    return figure


def main(argv=None):
    force_map_main(argv, __doc__, "S1", read_snapshot, class_force_map_figure)


def from_snakemake(rule):
    return sample_arguments(rule) + figure_arguments(rule)


if __name__ == "__main__":
    run(main, from_snakemake, globals())
