"""The workflow the Snakemake way: partial targets, dry runs, and the build rule."""
import shutil

from conftest import ROOT, run_snakemake

STUDY = "pytest-partial"


def test_partial_target_builds_only_what_it_needs():
    shutil.rmtree(ROOT / "results" / STUDY, ignore_errors=True)
    try:
        target = f"results/{STUDY}/shapes.h5"
        args = ["--configfile", "config/smoke.yaml", "--config", f"study={STUDY}", "-c", "1"]
        result = run_snakemake(target, *args)
        assert result.returncode == 0, result.stderr
        assert (ROOT / target).exists()
        assert not (ROOT / "results" / STUDY / "figures").exists()
        dry = run_snakemake("-n", *args)
        assert dry.returncode == 0, dry.stderr
        assert "rule fig02" in dry.stdout and "rule shapes:" not in dry.stdout
    finally:
        shutil.rmtree(ROOT / "results" / STUDY, ignore_errors=True)


def test_dry_run_of_each_stock_config_is_clean():
    for name in ("smoke", "config", "paper", "tradeoff"):
        result = run_snakemake("-n", "--configfile", f"config/{name}.yaml")
        assert result.returncode == 0, result.stderr


def test_replicas_are_runs_from_their_own_seeds():
    result = run_snakemake("-n", "-p", "--configfile", "config/smoke.yaml", "--config", "replicas=3", "study=pytest-replicas")
    assert result.returncode == 0, result.stderr
    # the study's own deposits (the trade study's have their own seeds)
    deposits = [line for line in result.stdout.splitlines() if "polyshear deposit" in line and "/tradeoff/" not in line]
    seeds = sorted(line.split("--seed ")[1].split()[0] + " " + line.split(" -o ")[1].split()[0] for line in deposits)
    # smoke's seed is 7: replica k of each sample deposits with 7 + k - 1
    assert seeds == ["7 results/pytest-replicas/S1/deposit.h5", "7 results/pytest-replicas/S2/deposit.h5",
                     "8 results/pytest-replicas/S1-r2/deposit.h5", "8 results/pytest-replicas/S2-r2/deposit.h5",
                     "9 results/pytest-replicas/S1-r3/deposit.h5", "9 results/pytest-replicas/S2-r3/deposit.h5"]
    assert "results/pytest-replicas/tables/S2-r3_snapshots.csv" in result.stdout
