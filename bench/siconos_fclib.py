#!/usr/bin/python3
"""Siconos' frictional-contact solvers on fclib problems (ours, from `polyshear_bench
replay record --fclib DIR`, or any other), scored by the one accuracy measure every
variant is compared by: the natural-map residual over 1 + |q| of the impulses they
return (tools/residual_split.py computes it), with the wall time of the solve.

Siconos (Debian's python3-siconos) is a peer code for side-by-side runs, never a
dependency: without it the script says so and exits 0.

  bench/siconos_fclib.py PROBLEM.hdf5 [...] [--solver NSN_AC] [--tol 1e-5] [--iterations 100]
                         [--from-guess]

The solver is a SICONOS_FRICTION_3D_<NAME> of siconos.numerics that takes a sparse
(compressed-column) W: the nonsmooth Newton solvers NSN_AC, NSN_FB, NSN_NM. Its own
error and stopping test are Siconos'; the residual printed beside them is ours. It starts
from r = 0, or with --from-guess from the file's guess (/guesses/1/r: for our problems the
warm start the engine's own solve began from)."""
import argparse
import os
import sys
import time

import h5py
import numpy as np
import scipy.sparse

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tools"))
from residual_split import split  # noqa: E402


def read_problem(path):
    """W (compressed column, as fclib stores it), q and mu of an fclib local problem."""
    try:
        with h5py.File(path, "r") as handle:
            local = handle["fclib_local"]
            rows, columns = int(local["W/m"][0]), int(local["W/n"][0])
            matrix = scipy.sparse.csc_matrix((local["W/x"][()], local["W/i"][()], local["W/p"][()]),
                                             shape=(rows, columns))
            q, mu = local["vectors/q"][()], local["vectors/mu"][()]
    except (OSError, KeyError) as error:
        raise SystemExit(f"siconos_fclib: {path}: not an fclib local problem ({error})")
    if not (rows == columns == len(q) == 3 * len(mu)):
        raise SystemExit(f"siconos_fclib: {path}: W is {rows} x {columns}, q has {len(q)} rows, mu {len(mu)}: "
                         "not three unknowns a point")
    return matrix, q, mu


def read_guess(path, size):
    """The file's first guess r (/guesses/1/r), of `size` unknowns."""
    with h5py.File(path, "r") as handle:
        if "guesses/1/r" not in handle:
            raise SystemExit(f"siconos_fclib: {path}: --from-guess, but the file has no guess (/guesses/1/r)")
        guess = handle["guesses/1/r"][()]
    if len(guess) != size:
        raise SystemExit(f"siconos_fclib: {path}: its guess has {len(guess)} rows, q {size}")
    return guess


def natural_residual(matrix, q, mu, impulses):
    """The natural-map residual over 1 + |q| of impulses r, at u = W r + q."""
    velocities = matrix @ impulses + q
    return split(q.reshape(-1, 3), mu, impulses.reshape(-1, 3), velocities.reshape(-1, 3))["residual"]


def solve(numerics, matrix, q, mu, solver, tolerance, iterations, start=None):
    """Siconos' solve from r = start (default 0): (impulses, info, iterations done, its
    error, seconds)."""
    # a copy in Siconos' own index width (no conversion warning; scipy's constructor
    # would narrow the indices again), leaving the caller's matrix as it was
    csc = matrix.tocsc(copy=True)
    csc.indices = csc.indices.astype(np.int64)
    csc.indptr = csc.indptr.astype(np.int64)
    problem = numerics.FrictionContactProblem(3, numerics.NumericsMatrix(csc), q, mu)
    options = numerics.SolverOptions(getattr(numerics, "SICONOS_FRICTION_3D_" + solver))
    options.iparam[numerics.SICONOS_IPARAM_MAX_ITER] = iterations
    options.dparam[numerics.SICONOS_DPARAM_TOL] = tolerance
    impulses = np.zeros(len(q)) if start is None else np.array(start, dtype=float)
    velocities = np.zeros(len(q))
    start = time.perf_counter()
    info = numerics.fc3d_driver(problem, impulses, velocities, options)
    seconds = time.perf_counter() - start
    return (impulses, info, options.iparam[numerics.SICONOS_IPARAM_ITER_DONE],
            options.dparam[numerics.SICONOS_DPARAM_RESIDU], seconds)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("problems", nargs="+", help="fclib local problem files (.hdf5)")
    parser.add_argument("--solver", default="NSN_AC", help="SICONOS_FRICTION_3D_<SOLVER> (default NSN_AC)")
    parser.add_argument("--tol", type=float, default=1e-5, help="Siconos' tolerance (default 1e-5)")
    parser.add_argument("--iterations", type=int, default=100, help="Siconos' iteration cap (default 100)")
    parser.add_argument("--from-guess", action="store_true", help="start from the file's guess, not r = 0")
    args = parser.parse_args(argv)
    try:
        import siconos.numerics as numerics
    except ImportError:
        print("siconos_fclib: Siconos is not installed (apt-get install python3-siconos); nothing run")
        return 0
    if not hasattr(numerics, "SICONOS_FRICTION_3D_" + args.solver):
        parser.error(f"--solver {args.solver}: siconos.numerics has no SICONOS_FRICTION_3D_{args.solver}")
    print("problem,solver,tolerance,start,info,iterations,seconds,siconos_error,natural_residual")
    for path in args.problems:
        matrix, q, mu = read_problem(path)
        start = read_guess(path, len(q)) if args.from_guess else None
        impulses, info, done, error, seconds = solve(numerics, matrix, q, mu, args.solver, args.tol,
                                                     args.iterations, start)
        print(f"{path},{args.solver},{args.tol:g},{'guess' if args.from_guess else 'zero'},{info},{done},"
              f"{seconds:.3f},{error:.3e},"
              f"{natural_residual(matrix, q, mu, impulses):.3e}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
