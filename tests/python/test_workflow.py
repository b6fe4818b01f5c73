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
