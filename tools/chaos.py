#!/usr/bin/python3
"""The workflow chaos test: a study killed anywhere resumes to the same bytes.

  tools/chaos.py [--kills N] [--seed S] [--config config/smoke.yaml] [--keep]

Runs the study of CONFIG once uninterrupted (the reference), then again from nothing
while killing the whole Snakemake process group (SIGKILL) N times at random moments,
each time rerunning Snakemake (--rerun-incomplete) until it finishes. Kills land
early and late alike: each waits 2-8 % of the reference's wall time, at random. The
study's checkpoints are made frequent (compress.checkpoint_every and
shear.checkpoint_every 0.2 s), so kills also land mid-checkpoint. Then every file of
results/<study>/ is compared byte for byte with the reference's.

Not compared, and why: logs/ and benchmarks/ (wall times, and a killed job's log is
its rerun's), tradeoff/tradeoff.{csv,md} and tradeoff/pareto.{png,pdf} (the trade
study's costs are measured wall times), tradeoff/extremes.md and report.html (they
embed measured times); tradeoff/extremes.csv is compared without its wall_s column, and
tradeoff/effects.csv without its wall_s and shear_s_per_strain (measured costs). Every
other file must be identical: HDF5 files carry no time stamps, figures no creation
date, the program is deterministic for a fixed seed and thread count.

Prints each kill (when, which jobs were running), the reruns, and the outcome; exits
1 on any difference or on a study that never finishes. CI runs the short mode
(tools/test.sh, --kills 5); the issue's full test is --kills 20 (about 10 minutes on
2 cores). Run with /usr/bin/python3.
"""
import argparse
import csv
import hashlib
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
NOT_COMPARED = (re.compile(r"^(logs|benchmarks)/"),
                re.compile(r"^tradeoff/(tradeoff\.(csv|md)|pareto\.(png|pdf)|extremes\.md)$"),
                re.compile(r"^report\.html$"))
# compared without their columns of measured wall times
TIMED_COLUMNS = {"tradeoff/extremes.csv": ("wall_s",), "tradeoff/effects.csv": ("wall_s", "shear_s_per_strain")}


def without_columns(text, columns):
    """A CSV's text (comment lines kept) without the named columns."""
    lines, kept = [], None
    for line in text.splitlines():
        if line.startswith("#"):
            lines.append(line)
            continue
        fields = next(csv.reader([line]))
        if kept is None:
            kept = [index for index, name in enumerate(fields) if name not in columns]
        lines.append(",".join(fields[index] for index in kept))
    return "\n".join(lines)


def snakemake(config, extra=()):
    return ["snakemake", "--cores", "all", "--configfile", str(config), "--rerun-incomplete", *extra]


def digests(folder):
    """{relative path: sha256} of every compared file under folder."""
    found = {}
    for path in sorted(folder.rglob("*")):
        relative = path.relative_to(folder).as_posix()
        if path.is_file() and not any(pattern.search(relative) for pattern in NOT_COMPARED):
            content = path.read_bytes()
            if relative in TIMED_COLUMNS:
                content = without_columns(content.decode(), TIMED_COLUMNS[relative]).encode()
            found[relative] = hashlib.sha256(content).hexdigest()
    return found


def running_jobs(output):
    """The rules a Snakemake output shows started and not finished."""
    started, finished = {}, set()
    for block in re.split(r"\n(?=\[[A-Z][a-z]{2} )", output):
        rule = re.search(r"^(?:local)?rule (\w+):", block, re.M)
        job = re.search(r"jobid: (\d+)", block)
        if rule and job:
            started[job.group(1)] = rule.group(1)
        done = re.search(r"Finished job (\d+)\.", block)
        if done:
            finished.add(done.group(1))
    return sorted(rule for job, rule in started.items() if job not in finished)


def unlock(config):
    # a killed Snakemake leaves its lock; a user's next step is --unlock, and so is ours
    subprocess.run(snakemake(config, ["--unlock"]), cwd=ROOT, check=True, capture_output=True)


def run_with_kills(config, kills, reference_seconds, rng, log):
    """Runs the study, killing it up to `kills` times (fewer when it finishes first);
    returns the kills made and the reruns needed after them."""
    made = 0
    while made < kills:
        unlock(config)
        with tempfile.TemporaryFile(mode="w+") as output:
            process = subprocess.Popen(snakemake(config), cwd=ROOT, stdout=output, stderr=subprocess.STDOUT,
                                       start_new_session=True, text=True)
            wait = rng.uniform(0.02, 0.08) * reference_seconds
            try:
                code = process.wait(timeout=wait)
            except subprocess.TimeoutExpired:
                os.killpg(process.pid, signal.SIGKILL)
                process.wait()
                code = None
            output.seek(0)
            text = output.read()
        if code == 0:
            log(f"the study finished within {wait:.1f} s, before kill {made + 1}: {made} kills made")
            return made, 0
        if code is not None:
            raise SystemExit(f"chaos: snakemake stopped by itself (exit {code}) after a kill:\n{text[-2000:]}")
        made += 1
        log(f"kill {made}: SIGKILL after {wait:.1f} s, running: {', '.join(running_jobs(text)) or '(between jobs)'}")
    reruns = 0
    while True:
        reruns += 1
        unlock(config)
        result = subprocess.run(snakemake(config), cwd=ROOT, capture_output=True, text=True)
        if result.returncode == 0:
            log(f"rerun {reruns}: finished")
            return made, reruns
        log(f"rerun {reruns}: exit {result.returncode}: {result.stdout[-400:]}{result.stderr[-400:]}")
        if reruns >= 3:
            raise SystemExit("chaos: the study did not finish after 3 reruns")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--kills", type=int, default=20)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--config", type=Path, default=ROOT / "config" / "smoke.yaml")
    parser.add_argument("--keep", action="store_true", help="keep the reference and the chaos study's results")
    args = parser.parse_args()
    if args.kills < 1:
        parser.error("--kills must be at least 1")

    settings = yaml.safe_load(args.config.read_text())
    study = settings["study"]
    for stage in ("compress", "shear"):
        settings.setdefault(stage, {})["checkpoint_every"] = 0.2
    results = ROOT / "results" / study
    reference = ROOT / "results" / f".chaos-reference-{study}"
    rng = random.Random(args.seed)

    def log(line):
        print(f"chaos: {line}", flush=True)

    with tempfile.TemporaryDirectory() as scratch:
        config = Path(scratch) / "chaos.yaml"
        config.write_text(yaml.safe_dump(settings))
        shutil.rmtree(results, ignore_errors=True)
        shutil.rmtree(reference, ignore_errors=True)
        unlock(config)
        start = time.monotonic()
        subprocess.run(snakemake(config, ["--quiet", "rules"]), cwd=ROOT, check=True)
        reference_seconds = time.monotonic() - start
        log(f"reference run: {reference_seconds:.0f} s")
        results.rename(reference)
        made, reruns = run_with_kills(config, args.kills, reference_seconds, rng, log)

    expected, found = digests(reference), digests(results)
    differing = sorted(path for path in expected.keys() & found.keys() if expected[path] != found[path])
    missing, extra = sorted(expected.keys() - found.keys()), sorted(found.keys() - expected.keys())
    leftovers = sorted(p.relative_to(results).as_posix() for p in results.rglob("*")
                       if p.is_file() and (".tmp-" in p.name or p.name.endswith(".checkpoint")))
    log(f"{made} kills, {reruns} reruns, {len(found)} files compared")
    for label, paths in (("differ", differing), ("missing", missing), ("extra", extra), ("left behind", leftovers)):
        for path in paths:
            log(f"{label}: {path}")
    if not args.keep:
        shutil.rmtree(reference, ignore_errors=True)
    if made < args.kills:
        log(f"note: the study finished after {made} of the {args.kills} kills asked")
    if differing or missing or extra or leftovers:
        log("FAILED: the killed study did not end in the reference's bytes")
        return 1
    log("passed: the killed study ended in the reference's bytes")
    return 0


if __name__ == "__main__":
    sys.exit(main())
