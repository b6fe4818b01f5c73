#!/usr/bin/python3
"""Helpers of the Yade peer comparison (bench/yade_peer.sh); run with /usr/bin/python3.

  yade_compare.py box PACKING.h5 BOX.json
      the box of a polyshear packing (inner faces of its six walls), its density and
      particle count, for bench/yade_triaxial.py
  yade_compare.py compare --polyshear SHEAR.h5 --polyshear-wall S --yade-dir DIR --csv OUT.csv
      both curves from the wall stresses, computed the same way, side by side

Stresses (compression positive, Pa), for both codes, from the walls only:
sigma1 = the top wall's force over its current area; sigma_x, sigma_y = the means of
the two x walls and of the two y walls; sigma2 = max(sigma_x, sigma_y), sigma3 = min;
q = (sigma1 - sigma3) / 3, p = (sigma1 + sigma2 + sigma3) / 3 (the paper's, and
polyshear's series' from its internal stress). Strains: dH/H0 and
eps_p = ln(V / V0), V the box between the walls' inner faces, V0 and H0 at the start of
the shear (polyshear's definitions, docs/file-formats.md).
"""
import argparse
import csv
import json
import math
import os
import sys

STRAINS = (0.01, 0.02, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3)


def box_command(args):
    import h5py
    import numpy as np
    with h5py.File(args.packing, "r") as f:
        kind = f.attrs.get("polyshear_kind")
        kind = kind.decode() if isinstance(kind, bytes) else kind
        if kind != "packing":
            sys.exit(f"yade_compare: {args.packing} is not a polyshear packing file (kind {kind!r})")
        position = f["/walls/position"][()]
        normal = f["/walls/normal"][()]
        density = float(f["/particles"].attrs["density"])
        shape = f["/particles/shape"][()] if "shape" in f["/particles"] else np.zeros(0)
        count = int(f["/particles"].attrs["count"])
        diameter = f["/particles/diameter"][()]
    if np.any(shape != 0):
        sys.exit(f"yade_compare: {args.packing} holds polyhedra; the Yade comparison takes spheres only")
    lo, hi = [], []
    for axis in range(3):
        for k, sign in ((2 * axis, 1.0), (2 * axis + 1, -1.0)):
            expected = np.zeros(3)
            expected[axis] = sign
            if not np.allclose(normal[k], expected, atol=1e-12):
                sys.exit(f"yade_compare: wall {k} of {args.packing} is not axis-aligned ({normal[k]})")
        lo.append(float(position[2 * axis][axis]))
        hi.append(float(position[2 * axis + 1][axis]))
    extent = [h - l for l, h in zip(lo, hi)]
    volume = extent[0] * extent[1] * extent[2]
    box = {"source": os.path.abspath(args.packing), "lo": lo, "hi": hi, "extent": extent,
           "density": density, "particles": count,
           "solid_fraction": float(np.sum(np.pi / 6 * diameter ** 3) / volume)}
    with open(args.out, "w") as out:
        json.dump(box, out, indent=1)
    print(f"yade_compare: box {extent[0]:.4g} x {extent[1]:.4g} x {extent[2]:.4g} m, {count} spheres, "
          f"density {density:g}, solid fraction {box['solid_fraction']:.4f} -> {args.out}")


def stresses(walls):
    """walls: compressive stress on x-, x+, y-, y+, z-, z+ -> sigma1, sigma2, sigma3, p, q."""
    s1 = walls[5]
    sx = (walls[0] + walls[1]) / 2
    sy = (walls[2] + walls[3]) / 2
    s2, s3 = max(sx, sy), min(sx, sy)
    p = (s1 + s2 + s3) / 3
    return s1, s2, s3, p, (s1 - s3) / 3


def curve_row(code, step, time, strain, epsp, extent, walls):
    s1, s2, s3, p, q = stresses(walls)
    return {"code": code, "step": int(step), "time": float(time), "vertical_strain": float(strain),
            "sigma1": s1, "sigma2": s2, "sigma3": s3, "p": p, "q": q, "q_over_p": q / p if p else math.nan,
            "epsp": float(epsp), "Lx": float(extent[0]), "Ly": float(extent[1]), "Lz": float(extent[2])}


def polyshear_curve(path):
    import h5py
    with h5py.File(path, "r") as f:
        s = f["/series"]
        step, time, strain = s["step"][()], s["time"][()], s["vertical_strain"][()]
        epsp, extent, walls = s["epsp"][()], s["extent"][()], s["wall_stress"][()]
        particles = int(f["/final/particles"].attrs["count"])
        settings = f.attrs.get("settings")
    rows = [curve_row("polyshear", step[k], time[k], strain[k], epsp[k], extent[k], walls[k])
            for k in range(len(step))]
    settings = json.loads(settings.decode() if isinstance(settings, bytes) else settings) if settings else {}
    return rows, particles, settings


def yade_curve(directory):
    rows = []
    with open(os.path.join(directory, "yade_series.csv")) as table:
        for r in csv.DictReader(line for line in table if not line.startswith("#")):
            rows.append(curve_row("yade", r["step"], r["time"], r["vertical_strain"], r["epsp"],
                                  [r["Lx"], r["Ly"], r["Lz"]], [float(r[f"wall{k}"]) for k in range(6)]))
    with open(os.path.join(directory, "yade_info.json")) as f:
        info = json.load(f)
    return rows, info


def sample(rows, key, strain, window):
    """mean of `key` over the rows with |dH/H0 - strain| <= window (window 0: linear interpolation)."""
    last = rows[-1]["vertical_strain"]
    if strain > last + 1e-9:
        return math.nan
    if window > 0:
        values = [r[key] for r in rows if abs(r["vertical_strain"] - strain) <= window]
        return sum(values) / len(values) if values else math.nan
    for a, b in zip(rows, rows[1:]):
        if a["vertical_strain"] <= strain <= b["vertical_strain"]:
            span = b["vertical_strain"] - a["vertical_strain"]
            t = (strain - a["vertical_strain"]) / span if span > 0 else 0
            return a[key] + t * (b[key] - a[key])
    return rows[-1][key]


def mean_over(rows, key, low, high):
    values = [r[key] for r in rows if low <= r["vertical_strain"] <= high]
    return (sum(values) / len(values), len(values)) if values else (math.nan, 0)


def fmt(value, spec):
    """format(value, spec), or '-' padded to the spec's width for a missing number."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        width = "".join(ch for ch in spec.split(".")[0] if ch.isdigit())
        return format("-", "<" + width) if width else "-"
    return format(value, spec)


def compare_command(args):
    ps_rows, ps_particles, ps_settings = polyshear_curve(args.polyshear)
    y_rows, y_info = yade_curve(args.yade_dir)
    ps_steps = ps_rows[-1]["step"]
    y_steps = y_info["shear"]["steps"]
    y_particles = y_info["particles"]
    summary = {
        "polyshear": {"particles": ps_particles, "dt": ps_settings.get("time_step", ps_settings.get("dt")),
                      "steps": ps_steps, "wall_s": args.polyshear_wall,
                      "s_per_particle_step": args.polyshear_wall / (ps_steps * ps_particles) if ps_steps else math.nan,
                      "final_strain": ps_rows[-1]["vertical_strain"], "threads": args.threads},
        "yade": {"particles": y_particles, "dt": y_info["settings"]["dt"], "steps": y_steps,
                 "wall_s": y_info["shear"]["wall_s"], "settle_steps": y_info["settle"]["steps"],
                 "settle_wall_s": y_info["settle"]["wall_s"],
                 "s_per_particle_step": y_info["shear"]["s_per_particle_step"],
                 "final_strain": y_rows[-1]["vertical_strain"], "threads": y_info["threads"],
                 "version": y_info["yade_version"]},
        "window": args.window, "samples": [],
    }
    for code, rows in (("polyshear", ps_rows), ("yade", y_rows)):
        mean, n = mean_over(rows, "q_over_p", 0.2, 0.3)
        summary[code]["mean_q_over_p_20_30"] = mean
        summary[code]["rows_20_30"] = n
        summary[code]["mean_epsp_20_30"] = mean_over(rows, "epsp", 0.2, 0.3)[0]
    for strain in STRAINS:
        summary["samples"].append({
            "vertical_strain": strain,
            "polyshear_q_over_p": sample(ps_rows, "q_over_p", strain, args.window),
            "yade_q_over_p": sample(y_rows, "q_over_p", strain, args.window),
            "polyshear_epsp": sample(ps_rows, "epsp", strain, args.window),
            "yade_epsp": sample(y_rows, "epsp", strain, args.window)})

    with open(args.csv, "w", newline="") as out:
        columns = list(ps_rows[0].keys())
        out.write("# both curves of bench/yade_peer.sh, from the wall stresses (Pa, compression positive): "
                  "q = (sigma1 - sigma3)/3, p = (sigma1 + sigma2 + sigma3)/3, epsp = ln(V/V0)\n")
        writer = csv.DictWriter(out, fieldnames=columns, lineterminator="\n")
        writer.writeheader()
        for row in ps_rows + y_rows:
            writer.writerow({k: (repr(v) if isinstance(v, float) else v) for k, v in row.items()})
    if args.json:
        with open(args.json, "w") as out:
            json.dump(summary, out, indent=1)

    p, y = summary["polyshear"], summary["yade"]
    print()
    print("                              polyshear (rigid, NLGS)   Yade " + y["version"] + " (soft DEM)")
    print(f"  particles                   {p['particles']:<25d} {y['particles']}")
    print(f"  threads                     {str(p['threads']):<25s} {y['threads']}")
    print(f"  time step (s)               {fmt(p['dt'], '<25.3g')} {fmt(y['dt'], '.3g')}")
    print(f"  shear steps                 {p['steps']:<25d} {y['steps']}  (+ {y['settle_steps']} re-equilibration "
          f"steps, {y['settle_wall_s']:.1f} s)")
    print(f"  shear wall time (s)         {p['wall_s']:<25.1f} {y['wall_s']:.1f}")
    print(f"  s per particle-step         {p['s_per_particle_step']:<25.3g} {y['s_per_particle_step']:.3g}")
    print(f"  wall time per strain (s/%)  {p['wall_s'] / (100 * p['final_strain']):<25.3g} "
          f"{y['wall_s'] / (100 * y['final_strain']):.3g}")
    print(f"  final dH/H0                 {p['final_strain']:<25.4f} {y['final_strain']:.4f}")
    window = f"mean over dH/H0 +- {args.window:g}" if args.window > 0 else "linear interpolation"
    print(f"\n  q/p and eps_p from the walls ({window}):")
    print("    dH/H0   q/p polyshear   q/p Yade   eps_p polyshear   eps_p Yade")
    for s in summary["samples"]:
        print(f"    {s['vertical_strain']:<6.2f}  {fmt(s['polyshear_q_over_p'], '<14.4f')}  "
              f"{fmt(s['yade_q_over_p'], '<9.4f')}  {fmt(s['polyshear_epsp'], '<16.5f')}  "
              f"{fmt(s['yade_epsp'], '.5f')}")
    print(f"    20-30 % mean q/p: polyshear {fmt(p['mean_q_over_p_20_30'], '.4f')} ({p['rows_20_30']} rows), "
          f"Yade {fmt(y['mean_q_over_p_20_30'], '.4f')} ({y['rows_20_30']} rows)")
    print(f"  both curves -> {args.csv}")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    b = sub.add_parser("box", help="box, density and count of a polyshear packing -> JSON")
    b.add_argument("packing")
    b.add_argument("out")
    c = sub.add_parser("compare", help="both curves side by side")
    c.add_argument("--polyshear", required=True, help="shear file (HDF5) of polyshear shear")
    c.add_argument("--polyshear-wall", type=float, required=True, help="wall time of polyshear shear (s)")
    c.add_argument("--threads", default="1", help="polyshear's --threads, for the table")
    c.add_argument("--yade-dir", required=True, help="directory of yade_series.csv and yade_info.json")
    c.add_argument("--csv", required=True, help="both curves (CSV)")
    c.add_argument("--json", help="the summary (JSON)")
    c.add_argument("--window", type=float, default=0.005,
                   help="half-width in dH/H0 of the mean at each sampled strain (0.005); 0: interpolate")
    args = parser.parse_args()
    (box_command if args.command == "box" else compare_command)(args)


if __name__ == "__main__":
    main()
