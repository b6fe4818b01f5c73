#!/usr/bin/env python3
"""Snakemake cluster-status for SLURM: prints running, success or failed for a job id.

Without it Snakemake learns of a job's end only from its outputs appearing, so a job
that SLURM killed (time or memory limit, node failure) would be waited for forever.
"""
import subprocess
import sys

SUCCESS = {"COMPLETED"}
RUNNING = {"PENDING", "CONFIGURING", "RUNNING", "COMPLETING", "REQUEUED", "RESIZING", "SUSPENDED", "STAGE_OUT"}


def snakemake_status(slurm_state):
    """Snakemake's word for a SLURM job state ("CANCELLED by 42" reads as CANCELLED)."""
    words = slurm_state.split()
    if not words:  # not in the accounting database yet: just submitted
        return "running"
    state = words[0].rstrip("+")
    if state in SUCCESS:
        return "success"
    if state in RUNNING:
        return "running"
    return "failed"  # FAILED, TIMEOUT, OUT_OF_MEMORY, CANCELLED, NODE_FAIL, PREEMPTED, ...


def job_state(job_id):
    """The state of the job's allocation (its first sacct line), empty if sacct knows none."""
    result = subprocess.run(
        ["sacct", "-j", job_id, "--format=State", "--noheader", "--parsable2", "-X"],
        capture_output=True, text=True, check=True)
    lines = result.stdout.strip().splitlines()
    return lines[0] if lines else ""


if __name__ == "__main__":
    # sbatch --parsable prints "id" or "id;cluster"
    print(snakemake_status(job_state(sys.argv[1].split(";")[0])))
