#!/usr/bin/python3
"""Interleaved medians of polyshear_bench runs: builds or thread counts compared on
the same packing, the order alternating between repeats (AB BA AB ...) so that a
change of load on a shared machine hits every variant alike.

  tools/bench_compare.py --repeats 3 --args "packing results/default/S2/compress.h5 10000 20 10" \
      old=/tmp/old/polyshear_bench:2 new=build/polyshear_bench:2 new-1=build/polyshear_bench:1

Each variant is NAME=BINARY:THREADS. Prints, per variant, the median and every value
of s per particle-step, the median s per contact-point sweep and the sweeps per step.
"""
import argparse
import os
import re
import statistics
import subprocess
import sys

FIGURES = {
    "particle_step": r"s per particle-step\s+(\S+)",
    "point_sweep": r"s per contact-point sweep\s+(\S+)",
    "sweeps": r"sweeps per step\s+(\S+)",
}
# printed by some builds only (an older build may lack them)
OPTIONAL_FIGURES = {
    "capped": r"steps at the sweep cap (\d+)",
    "natural_residual": r"natural-map residual\s+median (\S+),",
}


def parse_variant(text):
    name, separator, rest = text.partition("=")
    binary, separator2, threads = rest.rpartition(":")
    if not separator or not separator2 or not name or not binary or not threads.isdigit() or int(threads) < 1:
        raise argparse.ArgumentTypeError(f"variant {text!r}: expected NAME=BINARY:THREADS, THREADS >= 1")
    return name, binary, threads


def run_once(binary, threads, arguments):
    environment = dict(os.environ, OMP_NUM_THREADS=threads)
    done = subprocess.run([binary] + arguments, env=environment, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"{binary} {' '.join(arguments)} failed ({done.returncode}): {done.stderr.strip()}")
    figures = {}
    for key, pattern in FIGURES.items():
        match = re.search(pattern, done.stdout)
        if not match:
            sys.exit(f"{binary}: no '{key}' figure in its output")
        figures[key] = float(match.group(1))
    for key, pattern in OPTIONAL_FIGURES.items():
        match = re.search(pattern, done.stdout)
        if match:
            figures[key] = float(match.group(1))
    return figures


def optional_figures(figures):
    """The medians of the optional figures every run of a variant printed."""
    text = ""
    if all("capped" in run for run in figures):
        text += f"; steps at the cap {statistics.median(run['capped'] for run in figures):g}"
    if all("natural_residual" in run for run in figures):
        text += f"; natural-map residual {statistics.median(run['natural_residual'] for run in figures):.3g}"
    return text


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeats", type=int, default=3, help="runs of each variant (default 3)")
    parser.add_argument("--args", required=True, help="polyshear_bench arguments, one string")
    parser.add_argument("variants", nargs="+", type=parse_variant, help="NAME=BINARY:THREADS")
    options = parser.parse_args()
    if options.repeats < 1:
        parser.error("--repeats must be at least 1")
    arguments = options.args.split()
    runs = {name: [] for name, _, _ in options.variants}
    for repeat in range(options.repeats):
        order = options.variants if repeat % 2 == 0 else options.variants[::-1]
        for name, binary, threads in order:
            runs[name].append(run_once(binary, threads, arguments))
    print(f"polyshear_bench {options.args}; {options.repeats} interleaved repeats; medians")
    for name, figures in runs.items():
        per_step = [run["particle_step"] for run in figures]
        print(f"{name:12s} s per particle-step {statistics.median(per_step):.3g} "
              f"(all {', '.join(f'{value:.3g}' for value in per_step)}); "
              f"s per contact-point sweep {statistics.median(run['point_sweep'] for run in figures):.3g}; "
              f"sweeps per step {statistics.median(run['sweeps'] for run in figures):.1f}"
              + optional_figures(figures))


if __name__ == "__main__":
    main()
