# Yade side of the peer comparison (bench/yade_peer.sh): the triaxial test of
# `polyshear shear` on the same spheres, run by the soft-contact DEM code Yade.
#
#   yade -n -x -j 1 bench/yade_triaxial.py -- --particles P.csv --box box.json --out DIR [--strain 0.3]
#
# (the `--` keeps yade's own option parser off the script's options; `... -- --help`
# lists them). P.csv is `polyshear export PACKING.h5 --particles P.csv`; box.json is
# written by `bench/yade_compare.py box PACKING.h5` (the inner faces of the six walls
# and the density). Writes DIR/yade_series.csv (one row every --record-every-time
# seconds of simulated time during the shear, polyshear's axes, compression positive)
# and DIR/yade_info.json (settings, steps, wall times).
#
# Two stages, as in polyshear (compress, then shear):
#   1. re-equilibration: the rigid packing's tiny overlaps are not the equilibrium
#      overlaps of soft contacts, so all six walls are first stress-controlled at sigma0
#      (TriaxialStressController, stressMask 7) until Yade's unbalanced force is below
#      --unbalanced and the six wall stresses are within --stress-tolerance of sigma0
#      (or --max-settle-steps have run);
#   2. shear: bottom wall fixed, top wall moving down at --velocity (a TranslationEngine
#      after the controller, so a constant speed, not the controller's strain rate),
#      the four lateral walls stress-controlled at sigma0, until dH/H0 = --strain.
#
# Axes: Yade's TriaxialStressController takes y as the vertical (walls bottom/top),
# polyshear takes z. Positions are rotated (x, y, z)_polyshear -> (y, z, x)_Yade (a
# proper rotation: spheres, so nothing else changes) and the results are rotated back.
import argparse
import json
import math
import os
import sys
import time

from yade import O, utils
from yade.wrapper import (Bo1_Box_Aabb, Bo1_Sphere_Aabb, ForceResetter, FrictMat, InsertionSortCollider,
                          InteractionLoop, Ig2_Box_Sphere_ScGeom, Ig2_Sphere_Sphere_ScGeom,
                          Ip2_FrictMat_FrictMat_FrictPhys, Law2_ScGeom_FrictPhys_CundallStrack,
                          NewtonIntegrator, TranslationEngine, TriaxialStressController)
import yade.config


def parse(argv):
    parser = argparse.ArgumentParser(
        prog="yade -n -x bench/yade_triaxial.py --",
        description="Triaxial test of polyshear's shear on a polyshear sphere packing, in Yade")
    parser.add_argument("--particles", required=True, help="polyshear export --particles CSV")
    parser.add_argument("--box", required=True, help="box JSON from bench/yade_compare.py box")
    parser.add_argument("--out", required=True, help="output directory")
    parser.add_argument("--strain", type=float, default=0.3, help="vertical strain dH/H0 to reach (0.3)")
    parser.add_argument("--confining", type=float, default=1e4, help="sigma0 (Pa) of the lateral walls (1e4)")
    parser.add_argument("--velocity", type=float, default=0.1, help="downward speed of the top wall (m/s) (0.1)")
    parser.add_argument("--friction", type=float, default=0.5, help="particle-particle friction coefficient (0.5)")
    parser.add_argument("--wall-friction", type=float, default=0.0, help="particle-wall friction (0)")
    parser.add_argument("--stiffness-ratio", type=float, default=1e4,
                        help="k_n / (sigma0 d) (1e4): FrictMat.young = 2 x this x sigma0, since Yade's "
                             "k_n = E d1 d2 / (d1 + d2), E d / 2 for equal spheres")
    parser.add_argument("--kt-over-kn", type=float, default=None,
                        help="k_t / k_n = FrictMat.poisson (default: Yade's default poisson, 0.25)")
    parser.add_argument("--damping", type=float, default=0.2, help="NewtonIntegrator (Cundall) damping (0.2)")
    parser.add_argument("--safety", type=float, default=0.5, help="dt = SAFETY x PWaveTimeStep() (0.5)")
    parser.add_argument("--record-every-time", type=float, default=2e-3,
                        help="simulated seconds between two series rows (2e-3: polyshear's 10 steps of 2e-4 s)")
    parser.add_argument("--unbalanced", type=float, default=0.01, help="re-equilibration: unbalanced force below (0.01)")
    parser.add_argument("--stress-tolerance", type=float, default=0.01,
                        help="re-equilibration: |wall stress / sigma0 - 1| below, every wall (0.01)")
    parser.add_argument("--max-settle-steps", type=int, default=200000, help="re-equilibration step cap (200000)")
    parser.add_argument("--max-vel", type=float, default=1.0,
                        help="TriaxialStressController.max_vel (m/s), the servo's speed cap (1, Yade's default)")
    return parser.parse_args(argv)


# polyshear (x, y, z) -> Yade (X, Y, Z) = (y, z, x); back: (x, y, z) = (Z, X, Y)
def to_yade(v):
    return (v[1], v[2], v[0])


def to_polyshear(v):
    return (v[2], v[0], v[1])


# Yade's controller numbering: left/right x, bottom/top y, back/front z (ids 0..5 here)
LEFT, RIGHT, BOTTOM, TOP, BACK, FRONT = range(6)
# the Yade wall each polyshear wall is (x-, x+, y-, y+, z-, z+ of polyshear)
POLYSHEAR_WALL = [BACK, FRONT, LEFT, RIGHT, BOTTOM, TOP]
INWARD = {LEFT: (1, 0, 0), RIGHT: (-1, 0, 0), BOTTOM: (0, 1, 0), TOP: (0, -1, 0), BACK: (0, 0, 1), FRONT: (0, 0, -1)}


def read_particles(path):
    rows = []
    with open(path) as table:
        header = None
        for line in table:
            if line.startswith("#") or not line.strip():
                continue
            cells = line.strip().split(",")
            if header is None:
                header = cells
                for column in ("x", "y", "z", "d"):
                    if column not in header:
                        sys.exit(f"yade_triaxial: {path} has no column {column}")
                if "shape" in header:
                    sys.exit(f"yade_triaxial: {path} holds polyhedra; the Yade comparison takes spheres only")
                continue
            values = dict(zip(header, cells))
            rows.append((float(values["x"]), float(values["y"]), float(values["z"]), float(values["d"])))
    return rows


def main():
    args = parse(sys.argv[1:])
    os.makedirs(args.out, exist_ok=True)
    with open(args.box) as f:
        box = json.load(f)
    spheres = read_particles(args.particles)
    sigma0 = args.confining
    lo_p, hi_p = box["lo"], box["hi"]  # inner faces, polyshear axes
    lo, hi = to_yade(lo_p), to_yade(hi_p)
    diameters = [s[3] for s in spheres]
    d_mean = sum(diameters) / len(diameters)

    young = 2 * args.stiffness_ratio * sigma0
    poisson = args.kt_over_kn if args.kt_over_kn is not None else FrictMat().poisson
    grains = O.materials.append(FrictMat(young=young, poisson=poisson, density=box["density"],
                                         frictionAngle=math.atan(args.friction), label="grains"))
    walls_material = O.materials.append(FrictMat(young=young, poisson=poisson, density=box["density"],
                                                 frictionAngle=math.atan(args.wall_friction), label="walls"))

    # six boxes whose inner faces are the polyshear walls; thick and wide enough that
    # no sphere reaches past them while the box deforms
    thickness = max(diameters)
    size = [hi[k] - lo[k] for k in range(3)]
    half_span = [0.75 * size[k] + thickness for k in range(3)]  # 1.5 x the box in-plane, plus the corners
    centre = [(lo[k] + hi[k]) / 2 for k in range(3)]
    for wall in range(6):
        axis = {LEFT: 0, RIGHT: 0, BOTTOM: 1, TOP: 1, BACK: 2, FRONT: 2}[wall]
        upper = wall in (RIGHT, TOP, FRONT)
        c = list(centre)
        c[axis] = (hi[axis] + thickness / 2) if upper else (lo[axis] - thickness / 2)
        extents = list(half_span)
        extents[axis] = thickness / 2
        body = utils.box(center=c, extents=extents, fixed=True, wire=True, material=walls_material)
        assert O.bodies.append(body) == wall
    for x, y, z, d in spheres:
        O.bodies.append(utils.sphere(to_yade((x, y, z)), d / 2, material=grains))

    triax = TriaxialStressController(
        wall_left_id=LEFT, wall_right_id=RIGHT, wall_bottom_id=BOTTOM, wall_top_id=TOP,
        wall_back_id=BACK, wall_front_id=FRONT, thickness=thickness, internalCompaction=False,
        stressMask=7, goal1=-sigma0, goal2=-sigma0, goal3=-sigma0, max_vel=args.max_vel)
    press = TranslationEngine(ids=[TOP], translationAxis=(0, -1, 0), velocity=args.velocity, dead=True)
    O.engines = [
        ForceResetter(),
        InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Box_Aabb()]),
        InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Box_Sphere_ScGeom()],
                        [Ip2_FrictMat_FrictMat_FrictPhys()],
                        [Law2_ScGeom_FrictPhys_CundallStrack()]),
        triax,
        press,  # after the controller: it sets the top wall's velocity last
        NewtonIntegrator(damping=args.damping, gravity=(0, 0, 0)),
    ]
    pwave = utils.PWaveTimeStep()
    O.dt = args.safety * pwave

    def inner_box():
        """lo, hi of the inner faces, polyshear axes."""
        pos = [O.bodies[w].state.pos for w in range(6)]
        lo_y = (pos[LEFT][0] + thickness / 2, pos[BOTTOM][1] + thickness / 2, pos[BACK][2] + thickness / 2)
        hi_y = (pos[RIGHT][0] - thickness / 2, pos[TOP][1] - thickness / 2, pos[FRONT][2] - thickness / 2)
        return to_polyshear(lo_y), to_polyshear(hi_y)

    def wall_stresses():
        """compressive stress on each wall, polyshear order x-, x+, y-, y+, z-, z+ (Pa), and the extent."""
        blo, bhi = inner_box()
        extent = [bhi[k] - blo[k] for k in range(3)]
        stresses = []
        for k in range(6):
            wall = POLYSHEAR_WALL[k]
            axis = k // 2
            area = extent[(axis + 1) % 3] * extent[(axis + 2) % 3]
            force = O.forces.f(wall)
            inward = INWARD[wall]
            stresses.append(-sum(force[i] * inward[i] for i in range(3)) / area)
        return stresses, extent

    particle_volume = sum(math.pi / 6 * d ** 3 for d in diameters)

    # 1. re-equilibration at sigma0 on all six walls
    check_every = max(1, int(round(args.record_every_time / O.dt)))
    start = time.time()
    settled = False
    while O.iter < args.max_settle_steps:
        O.run(check_every, True)
        stresses, extent = wall_stresses()
        worst = max(abs(s / sigma0 - 1) for s in stresses)
        unbalanced = utils.unbalancedForce()
        if unbalanced < args.unbalanced and worst < args.stress_tolerance:
            settled = True
            break
    settle_wall = time.time() - start
    settle_steps = O.iter
    stresses, extent0 = wall_stresses()
    # the stiffness Yade gave the contacts: k_n / (sigma0 d), d the harmonic mean of the
    # two diameters (a sphere's own against a wall), and k_t / k_n
    kn_ratio, kt_ratio = [], []
    for contact in O.interactions:
        if not contact.isReal:
            continue
        d = [2 * O.bodies[i].shape.radius for i in (contact.id1, contact.id2) if i >= 6]
        d_h = d[0] if len(d) == 1 else 2 * d[0] * d[1] / (d[0] + d[1])
        kn_ratio.append(contact.phys.kn / (sigma0 * d_h))
        kt_ratio.append(contact.phys.ks / contact.phys.kn)
    settle_report = {"steps": settle_steps, "wall_s": settle_wall, "settled": settled,
                     "contacts": len(kn_ratio),
                     "kn_over_sigma0_d": [min(kn_ratio), max(kn_ratio)] if kn_ratio else None,
                     "kt_over_kn": [min(kt_ratio), max(kt_ratio)] if kt_ratio else None,
                     "unbalanced_force": utils.unbalancedForce(),
                     "worst_wall_stress_mismatch": max(abs(s / sigma0 - 1) for s in stresses),
                     "solid_fraction": particle_volume / (extent0[0] * extent0[1] * extent0[2]),
                     "extent": extent0}
    print("yade_triaxial: re-equilibration", json.dumps(settle_report), flush=True)

    # 2. shear: bottom fixed, top at constant speed, lateral walls at sigma0
    triax.stressMask = 5  # Yade x and z (polyshear y and x) stress-controlled; y (vertical) not
    triax.wall_bottom_activated = False
    triax.wall_top_activated = False  # the controller zeroes its velocity, the press sets it
    press.dead = False
    H0 = extent0[2]
    V0 = extent0[0] * extent0[1] * extent0[2]
    steps = int(math.ceil(args.strain * H0 / (args.velocity * O.dt)))
    rows = []
    shear_start_iter = O.iter

    def record():
        stresses, extent = wall_stresses()
        volume = extent[0] * extent[1] * extent[2]
        rows.append({"step": O.iter - shear_start_iter, "time": (O.iter - shear_start_iter) * O.dt,
                     "vertical_strain": (H0 - extent[2]) / H0, "epsp": math.log(volume / V0),
                     "Lx": extent[0], "Ly": extent[1], "Lz": extent[2],
                     **{f"wall{k}": stresses[k] for k in range(6)},
                     "unbalanced_force": utils.unbalancedForce()})

    record()
    record_every = check_every
    shear_wall = 0.0
    done = 0
    while done < steps:
        n = min(record_every, steps - done)
        tick = time.time()
        O.run(n, True)
        shear_wall += time.time() - tick  # the recording is not timed
        done += n
        record()

    with open(os.path.join(args.out, "yade_series.csv"), "w") as out:
        columns = list(rows[0].keys())
        out.write("# Yade " + yade.config.version + " run of bench/yade_triaxial.py; polyshear axes (z vertical); "
                  "wall0..5 = compressive stress (Pa) on the walls x-, x+, y-, y+, z-, z+\n")
        out.write(",".join(columns) + "\n")
        for row in rows:
            out.write(",".join(repr(row[c]) for c in columns) + "\n")
    info = {
        "yade_version": yade.config.version,
        "particles": len(spheres), "mean_diameter": d_mean,
        "threads": O.numThreads,
        "settings": {
            "sigma0": sigma0, "velocity": args.velocity, "friction": args.friction,
            "wall_friction": args.wall_friction, "density": box["density"],
            "young": young, "poisson_kt_over_kn": poisson,
            "kn_rule": "k_n = E d1 d2/(d1+d2) (Ip2_FrictMat_FrictMat_FrictPhys), sphere-box k_n = E d/2",
            "kn_over_sigma0_d": args.stiffness_ratio,
            "damping": args.damping, "pwave_time_step": pwave, "safety": args.safety, "dt": O.dt,
            "max_vel": args.max_vel, "stress_damping": triax.stressDamping,
            "wall_thickness": thickness, "gravity": 0,
            "engines": "ForceResetter, InsertionSortCollider, InteractionLoop(Ig2_Sphere_Sphere_ScGeom, "
                       "Ig2_Box_Sphere_ScGeom; Ip2_FrictMat_FrictMat_FrictPhys; "
                       "Law2_ScGeom_FrictPhys_CundallStrack), TriaxialStressController, "
                       "TranslationEngine (top wall), NewtonIntegrator"},
        "settle": settle_report,
        "shear": {"steps": steps, "wall_s": shear_wall, "H0": H0, "V0": V0, "target_strain": args.strain,
                  "s_per_particle_step": shear_wall / (steps * len(spheres)),
                  "final_strain": rows[-1]["vertical_strain"]},
    }
    with open(os.path.join(args.out, "yade_info.json"), "w") as out:
        json.dump(info, out, indent=1)
    print("yade_triaxial: shear", json.dumps(info["shear"]), flush=True)


main()
