"""The workflow the Snakemake way: partial targets, dry runs, and what a change reruns."""
import os
import shutil

from conftest import PROGRAM, ROOT, run_snakemake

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


def planned_commands(dry_run_stdout, *stages):
    """{output file: command line} of the program's STAGES (e.g. "compress") that a dry
    run with -p plans."""
    return {line.split(" -o ")[1].split()[0]: line for line in dry_run_stdout.splitlines()
            if any(f" {stage} -i " in line for stage in stages)}


def planned_rules(dry_run_stdout):
    """The rule names of the jobs a dry run (`snakemake -n`) plans."""
    return sorted(line.split()[1].rstrip(":") for line in dry_run_stdout.splitlines() if line.startswith("rule "))


def restore(stats, texts):
    """Puts files back as they were: their text, then their timestamps."""
    for path, text in texts.items():
        path.write_text(text)
    for path, stat in stats.items():
        os.utime(path, ns=(stat.st_atime_ns, stat.st_mtime_ns))


def test_reruns_follow_what_changed_in_meaning(tmp_path):
    study = "pytest-reruns"
    shutil.rmtree(ROOT / "results" / study, ignore_errors=True)
    target = f"results/{study}/S2/compress.h5"
    args = [target, "--configfile", "config/smoke.yaml", "--config", f"study={study}", "-c", "1"]
    source = ROOT / "src" / "solve" / "nlgs.cpp"
    physics_version = ROOT / "PHYSICS_VERSION"
    kept = {path: path.stat() for path in (source, physics_version, PROGRAM)}
    kept_text = {path: path.read_text() for path in (source, physics_version)}
    try:
        finished = run_snakemake(*args)
        assert finished.returncode == 0, finished.stderr
        # a comment edited in a source and the program rebuilt (newer than every output)
        # plan nothing
        source.write_text(kept_text[source] + "// a test's comment\n")
        os.utime(PROGRAM)
        assert "Nothing to be done" in run_snakemake("-n", *args).stdout
        restore(kept, kept_text)
        # a physics knob changed plans the stages it reaches, not the deposit before them
        changed = tmp_path / "friction.yaml"
        changed.write_text((ROOT / "config" / "smoke.yaml").read_text() + "physics:\n  friction: 0.4\n")
        friction = run_snakemake("-n", target, "--configfile", changed, "--config", f"study={study}")
        assert planned_rules(friction.stdout) == ["compress"], friction.stdout
        # the physics version touched but not changed plans nothing (snakemake compares
        # a small input's checksum with the one it recorded) ...
        os.utime(physics_version)
        assert "Nothing to be done" in run_snakemake("-n", *args).stdout
        # ... and changed, every stage that runs the program
        version = int(kept_text[physics_version].split("\n")[-2])
        physics_version.write_text(kept_text[physics_version].replace(f"\n{version}\n", f"\n{version + 1}\n"))
        assert planned_rules(run_snakemake("-n", *args).stdout) == ["compress", "deposit"]
        restore(kept, kept_text)
        # and forcing plans what it forces
        assert planned_rules(run_snakemake("-n", *args, "--forceall").stdout) == ["compress", "deposit"]
        assert planned_rules(run_snakemake("-n", *args, "--forcerun", "compress").stdout) == ["compress"]
    finally:
        restore(kept, kept_text)
        shutil.rmtree(ROOT / "results" / study, ignore_errors=True)


def test_the_long_stages_replace_a_stale_checkpoint_instead_of_failing():
    # a knob changed after a kill leaves a checkpoint of other settings: the rule must
    # not fail until someone deletes it, so every compress and shear passes the flag
    result = run_snakemake("-n", "-p", "--forceall", "--configfile", "config/smoke.yaml", "--config",
                           "study=pytest-stale")
    assert result.returncode == 0, result.stderr
    long_runs = [line for line in result.stdout.splitlines() if " compress -i " in line or " shear -i " in line]
    assert len(long_runs) >= 4
    assert all("--discard-stale-checkpoint" in line for line in long_runs), long_runs


def test_each_sample_compacts_at_its_own_friction_and_null_compacts_once(tmp_path):
    overlay = tmp_path / "compaction.yaml"
    overlay.write_text("study: pytest-compaction\nsamples:\n  S1: {compaction_friction: 0.07}\n"
                       "  S2: {compaction_friction: null}\n")
    result = run_snakemake("-n", "-p", "--forceall", "--configfile", "config/smoke.yaml", str(overlay))
    assert result.returncode == 0, result.stderr
    compressions = planned_commands(result.stdout, "compress")
    s1, s2 = (compressions[f"results/pytest-compaction/{sample}/compress.h5"] for sample in ("S1", "S2"))
    assert "--compaction-friction 0.07" in s1 and "--compaction-friction" not in s2
    assert all("--class-tolerance 0.1" in line for line in compressions.values())


def test_the_subspace_steps_reach_every_stepping_command(tmp_path):
    overlay = tmp_path / "subspace.yaml"
    overlay.write_text("study: pytest-subspace\nphysics: {subspace_every: 25, subspace_iterations: 7}\n")
    stepping = (" compress -i ", " shear -i ", " extremes ")
    for extra, flags in (([], "--subspace-every 10 --subspace-iterations 10"),
                         ([str(overlay)], "--subspace-every 25 --subspace-iterations 7")):
        result = run_snakemake("-n", "-p", "--forceall", "--configfile", "config/smoke.yaml", *extra,
                               "--config", "study=pytest-subspace")
        assert result.returncode == 0, result.stderr
        commands = [line for line in result.stdout.splitlines() if any(name in line for name in stepping)]
        assert any(" extremes " in line for line in commands) and len(commands) >= 5
        assert all(flags in line for line in commands), commands


def test_the_newton_finish_is_left_out_unless_asked_then_reaches_every_stepping_command(tmp_path):
    overlay = tmp_path / "newton.yaml"
    overlay.write_text("study: pytest-newton\nphysics: {newton_points: 500}\n")
    stepping = (" compress -i ", " shear -i ", " extremes ")
    for extra, asked in (([], False), ([str(overlay)], True)):
        result = run_snakemake("-n", "-p", "--forceall", "--configfile", "config/smoke.yaml", *extra,
                               "--config", "study=pytest-newton")
        assert result.returncode == 0, result.stderr
        commands = [line for line in result.stdout.splitlines() if any(name in line for name in stepping)]
        assert any(" extremes " in line for line in commands) and len(commands) >= 5
        if asked:
            assert all("--newton-points 500" in line for line in commands), commands
        else:
            assert not any("--newton-points" in line for line in commands), commands


def test_a_sample_runs_on_its_own_threads_else_the_studys(tmp_path):
    overlay = tmp_path / "threads.yaml"
    overlay.write_text("study: pytest-threads\nthreads: 2\nsamples:\n  S2: {threads: 1}\n")
    result = run_snakemake("-n", "-p", "--forceall", "-c", "2", "--configfile", "config/smoke.yaml", str(overlay))
    assert result.returncode == 0, result.stderr
    long_runs = planned_commands(result.stdout, "compress", "shear")
    for stage in ("compress", "shear"):
        assert "--threads 2 " in long_runs[f"results/pytest-threads/S1/{stage}.h5"]
        assert "--threads 1 " in long_runs[f"results/pytest-threads/S2/{stage}.h5"]
