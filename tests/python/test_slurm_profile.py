"""The SLURM profile: it dry-runs every stock config with each job's resources, its
sbatch line carries them, and its status script reads SLURM's job states."""
import functools
import os
import re
import shutil
import subprocess
import sys

import pytest
import yaml

from conftest import ROOT, run_snakemake

PROFILE = ROOT / "workflow" / "profiles" / "slurm"
sys.path.insert(0, str(PROFILE))
from status import snakemake_status  # noqa: E402

# the rules that run the engine or read its largest outputs
HEAVY_RULES = ("compress", "shear", "analyze")


def profile_settings():
    return yaml.safe_load((PROFILE / "config.yaml").read_text())


def profile_resources():
    """{rule: {resource: value}} from the profile's set-resources, plus "*" for the defaults."""
    settings = profile_settings()
    resources = {"*": dict(item.split("=") for item in settings["default-resources"])}
    for item in settings["set-resources"]:
        rule, assignment = item.split(":")
        name, value = assignment.split("=")
        resources.setdefault(rule, {})[name] = value
    return resources


@functools.lru_cache(maxsize=None)
def dry_run_jobs(*args):
    """[(rule, threads, {resource: value})] of a dry run with the profile (one run per args),
    every job included whatever is already built."""
    result = run_snakemake("--profile", PROFILE, "-n", "--forceall", *args)
    assert result.returncode == 0, result.stderr + result.stdout
    jobs = []
    for block in re.split(r"\n(?:local)?rule ", result.stdout)[1:]:
        rule = block.split(":", 1)[0]
        threads = re.search(r"^\s+threads: (\d+)$", block, re.M)
        resources = re.search(r"^\s+resources: (.*)$", block, re.M)
        pairs = dict(item.split("=", 1) for item in resources.group(1).split(", ")) if resources else {}
        jobs.append((rule, int(threads.group(1)) if threads else 1, pairs))
    return jobs


@pytest.mark.parametrize("config", ["config", "paper"])
def test_every_job_of_a_dry_run_gets_memory_and_run_time(config):
    jobs = dry_run_jobs("--configfile", f"config/{config}.yaml")
    expected = profile_resources()
    ran = {rule for rule, _, _ in jobs}
    assert set(HEAVY_RULES) <= ran
    for rule, threads, resources in jobs:
        if rule == "all":  # a local target rule, never submitted
            continue
        wanted = {**expected["*"], **expected.get(rule, {})}
        assert {name: resources.get(name) for name in ("mem_mb", "runtime")} == wanted, rule
        assert threads <= profile_settings()["cores"], rule


def test_heavy_rules_ask_for_more_than_the_defaults():
    resources = profile_resources()
    for rule in HEAVY_RULES:
        assert int(resources[rule]["mem_mb"]) > int(resources["*"]["mem_mb"]), rule
        assert int(resources[rule]["runtime"]) > int(resources["*"]["runtime"]), rule


def test_the_stages_ask_for_the_configs_threads():
    threads = {rule: count for rule, count, _ in dry_run_jobs("--configfile", "config/paper.yaml")}
    paper = yaml.safe_load((ROOT / "config" / "paper.yaml").read_text())
    assert threads["compress"] == threads["shear"] == paper["threads"]


def test_a_real_run_submits_each_job_with_its_resources(tmp_path):
    # a stand-in sbatch that records its arguments and refuses every job: the run
    # parses the workflow in cluster mode (no --cores given) and submits for real
    sbatch = tmp_path / "sbatch"
    sbatch.write_text(f'#!/bin/sh\necho "$@" >> {tmp_path}/calls\nexit 1\n')
    sbatch.chmod(0o755)
    study = "pytest-slurm"
    env = {**os.environ, "PATH": f"{tmp_path}:{os.environ['PATH']}"}
    try:
        result = subprocess.run(["snakemake", "--profile", PROFILE, "--config", f"study={study}", "--configfile",
                                 "config/smoke.yaml"], cwd=ROOT, capture_output=True, text=True, env=env)
    finally:
        shutil.rmtree(ROOT / "results" / study, ignore_errors=True)
        if (ROOT / "results" / "slurm").exists() and not any((ROOT / "results" / "slurm").iterdir()):
            (ROOT / "results" / "slurm").rmdir()  # made by the sbatch line; real job logs are kept
    assert result.returncode != 0 and "Error submitting jobscript" in result.stdout + result.stderr
    calls = (tmp_path / "calls").read_text().splitlines()
    assert len(calls) > 1  # restart-times resubmits a refused job
    resources = profile_resources()
    threads = {rule: count for rule, count, _ in dry_run_jobs("--configfile", "config/smoke.yaml")}
    for call in calls:
        options = dict(re.findall(r"--([a-z-]+)=(\S+)", call))
        rule = options["job-name"].removeprefix("polyshear-")
        wanted = {**resources["*"], **resources.get(rule, {})}
        assert options["mem"] == wanted["mem_mb"] and options["time"] == wanted["runtime"], call
        assert int(options["cpus-per-task"]) == threads[rule], call
        assert "--parsable" in call and call.split()[-1].endswith(".sh"), call


@pytest.mark.parametrize("state, status", [
    ("COMPLETED", "success"), ("RUNNING", "running"), ("PENDING", "running"), ("", "running"),
    ("TIMEOUT", "failed"), ("OUT_OF_MEMORY", "failed"), ("CANCELLED by 1234", "failed"), ("FAILED", "failed"),
    ("NODE_FAIL", "failed"), ("REQUEUED", "running"),
])
def test_status_reads_slurm_states(state, status):
    assert snakemake_status(state) == status


def test_status_script_asks_sacct_for_the_submitted_job(tmp_path):
    # a stand-in sacct that records its arguments and answers as SLURM would
    sacct = tmp_path / "sacct"
    sacct.write_text(f'#!/bin/sh\necho "$@" > {tmp_path}/arguments\necho TIMEOUT\n')
    sacct.chmod(0o755)
    env = {**os.environ, "PATH": f"{tmp_path}:{os.environ['PATH']}"}
    result = subprocess.run(["/usr/bin/python3", PROFILE / "status.py", "4242;cluster"], capture_output=True,
                            text=True, env=env)
    assert result.returncode == 0, result.stderr
    assert result.stdout == "failed\n"
    assert "-j 4242 " in (tmp_path / "arguments").read_text()
