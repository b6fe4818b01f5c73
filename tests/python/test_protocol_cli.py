"""deposit -> compress -> shear as a user runs them: equilibrium, kill and resume."""
import json
import signal
import subprocess
import time

import h5py
import numpy as np
import pytest
from conftest import PROGRAM
from outputs import text


@pytest.fixture(scope="module")
def compressed(tmp_path_factory):
    directory = tmp_path_factory.mktemp("protocol")
    subprocess.run([PROGRAM, "deposit", "-n", "80", "--seed", "4", "-o", directory / "deposit.h5"], check=True,
                   capture_output=True)
    subprocess.run([PROGRAM, "compress", "-i", directory / "deposit.h5", "-o", directory / "compress.h5",
                    "--threads", "1"], check=True, capture_output=True)
    return directory


def test_compressed_packing_reports_its_equilibrium(compressed):
    with h5py.File(compressed / "compress.h5") as handle:
        report = json.loads(text(handle["stage"].attrs["report"]))
    assert report["relative_kinetic_energy"] <= 1e-4
    assert report["stress_mismatch"] <= 0.01
    assert 0.4 < report["solid_fraction"] < 0.7 and report["z"] > 3


def shear_command(compressed, output, checkpoint_every):
    return [str(PROGRAM), "shear", "-i", str(compressed / "compress.h5"), "-o", str(output), "--max-strain", "0.03",
            "--snapshots", "0.02", "--series-every", "3", "--threads", "1",
            "--checkpoint-every", str(checkpoint_every)]


def read_result(path):
    with h5py.File(path) as handle:
        return {
            "series": {name: handle["series"][name][()] for name in handle["series"]},
            "final": handle["final/particles/position"][()],
            "snapshot": handle["snapshots/000/contacts/force"][()],
        }


def kill_after_first_checkpoint(command, checkpoint):
    """Runs the command until it has written its checkpoint, then kills it hard."""
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 120
    while not checkpoint.exists() and process.poll() is None and time.time() < deadline:
        time.sleep(0.05)
    assert checkpoint.exists(), "no checkpoint was written before the run ended"
    process.send_signal(signal.SIGKILL)
    process.wait()


def resume(command, output, checkpoint):
    assert not output.exists(), "the run ended before it could be killed: make it longer"
    rerun = subprocess.run(command, capture_output=True, text=True)
    assert rerun.returncode == 0, rerun.stderr
    assert "resuming from" in rerun.stderr
    assert not checkpoint.exists()


def test_killed_shear_resumes_to_the_same_state(compressed):
    uninterrupted = compressed / "straight.h5"
    subprocess.run(shear_command(compressed, uninterrupted, 1e6), check=True, capture_output=True)

    resumed = compressed / "resumed.h5"
    checkpoint = compressed / "resumed.h5.checkpoint"
    # checkpoints every 0.1 s: the whole run takes about 0.6 s here
    kill_after_first_checkpoint(shear_command(compressed, resumed, 0.1), checkpoint)
    resume(shear_command(compressed, resumed, 0.1), resumed, checkpoint)

    straight, again = read_result(uninterrupted), read_result(resumed)
    assert np.array_equal(straight["final"], again["final"])
    assert np.array_equal(straight["snapshot"], again["snapshot"])
    for name, values in straight["series"].items():
        assert np.array_equal(values, again["series"][name]), name


def test_killed_compression_resumes_to_the_same_state(compressed):
    def command(output):
        return [str(PROGRAM), "compress", "-i", str(compressed / "deposit.h5"), "-o", str(output), "--threads", "1",
                "--checkpoint-every", "0.3"]

    resumed = compressed / "compress-resumed.h5"
    checkpoint = compressed / "compress-resumed.h5.checkpoint"
    kill_after_first_checkpoint(command(resumed), checkpoint)
    resume(command(resumed), resumed, checkpoint)
    with h5py.File(compressed / "compress.h5") as straight, h5py.File(resumed) as again:
        for name in ("position", "orientation", "velocity"):
            assert np.array_equal(straight[f"particles/{name}"][()], again[f"particles/{name}"][()]), name
        assert straight["stage"].attrs["report"] == again["stage"].attrs["report"]


def compaction_command(compressed, output, checkpoint_every=1e6):
    return [str(PROGRAM), "compress", "-i", str(compressed / "deposit.h5"), "-o", str(output), "--threads", "1",
            "--compaction-friction", "0", "--checkpoint-every", str(checkpoint_every)]


def test_a_frictionless_compaction_packs_denser_then_settles_at_the_study_friction(compressed):
    output = compressed / "compacted.h5"
    subprocess.run(compaction_command(compressed, output), check=True, capture_output=True)
    with h5py.File(compressed / "compress.h5") as one, h5py.File(output) as two:
        single = json.loads(text(one["stage"].attrs["report"]))
        report = json.loads(text(two["stage"].attrs["report"]))
        friction = two["materials/friction"][()]
    compaction = report["compaction"]
    assert compaction["friction"] == 0 and compaction["solid_fraction"] > single["solid_fraction"] + 0.005
    assert 0 < compaction["steps"] < report["steps"] and compaction["time"] < report["time"]
    # the second equilibrium is at the study's friction, reached by the same criterion
    assert friction[0, 0] == 0.5
    assert report["relative_kinetic_energy"] <= 1e-4 and report["stress_mismatch"] <= 0.01
    assert "compaction" not in single


def test_a_compression_killed_while_settling_resumes_to_the_same_state(compressed):
    straight = compressed / "compacted-straight.h5"
    subprocess.run(compaction_command(compressed, straight), check=True, capture_output=True)
    resumed, checkpoint = compressed / "compacted-resumed.h5", compressed / "compacted-resumed.h5.checkpoint"
    process = subprocess.Popen(compaction_command(compressed, resumed, 0.05), stdout=subprocess.DEVNULL,
                               stderr=subprocess.DEVNULL)
    settling, deadline = False, time.time() + 120
    while not settling and process.poll() is None and time.time() < deadline:
        if checkpoint.exists():
            try:
                with h5py.File(checkpoint) as handle:
                    settling = handle["checkpoint/criterion"].attrs["settling"] == 1
            except OSError:  # replaced while being opened
                pass
        time.sleep(0.02)
    process.send_signal(signal.SIGKILL)
    process.wait()
    assert settling, "no checkpoint past the compaction was written before the run ended"
    resume(compaction_command(compressed, resumed, 0.05), resumed, checkpoint)
    with h5py.File(straight) as one, h5py.File(resumed) as two:
        for name in ("position", "orientation", "velocity"):
            assert np.array_equal(one[f"particles/{name}"][()], two[f"particles/{name}"][()]), name
        assert one["stage"].attrs["report"] == two["stage"].attrs["report"]


def test_a_checkpoint_of_other_settings_is_refused(compressed):
    output = compressed / "other.h5"
    kill_after_first_checkpoint(shear_command(compressed, output, 0.3), compressed / "other.h5.checkpoint")
    command = shear_command(compressed, output, 0.3) + ["--velocity", "0.2"]
    result = subprocess.run(command, capture_output=True, text=True)
    assert result.returncode == 1 and "made with other settings (velocity: 0.1 -> 0.2)" in result.stderr
    assert "--discard-stale-checkpoint" in result.stderr
    # the workflow's way: the stale checkpoint goes, saying so, and the run starts afresh
    result = subprocess.run(command + ["--discard-stale-checkpoint"], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert "deleting" in result.stderr and "(velocity: 0.1 -> 0.2)" in result.stderr
    assert "resuming from" not in result.stderr and output.exists()


def test_wasted_shears_are_refused_before_they_start(compressed):
    output = compressed / "wasted.h5"
    beyond = shear_command(compressed, output, 10) + ["--snapshots", "0.05"]
    result = subprocess.run(beyond, capture_output=True, text=True)
    assert result.returncode == 1 and "--snapshots 0.05 lies beyond --max-strain 0.03" in result.stderr
    deposit = [str(PROGRAM), "shear", "-i", str(compressed / "deposit.h5"), "-o", str(output), "--max-strain", "0.001",
               "--snapshots", "0.001"]
    result = subprocess.run(deposit, capture_output=True, text=True)
    assert result.returncode == 1 and "after its 'deposit' stage, not a compressed one" in result.stderr
    assert not output.exists()
    result = subprocess.run(deposit + ["--allow-uncompressed"], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr


@pytest.mark.parametrize("flags,message", [
    (["--dt", "5"], "--dt: 5 is outside the valid range [1e-09, 1]"),
    (["--restitution", "-1"], "--restitution: -1 is outside the valid range [0, 1]"),
    (["--frction", "0.3"], "--frction: no such flag of polyshear shear; did you mean --friction?"),
    (["--overlap-allowance", "0"], "--overlap-allowance: 0 is outside the valid range [1e-06, inf]"),
])
def test_command_line_errors_name_the_flag_and_its_range(compressed, flags, message):
    result = subprocess.run(shear_command(compressed, compressed / "bad.h5", 10) + flags, capture_output=True, text=True)
    assert result.returncode != 0 and message in result.stderr, result.stderr


def test_the_overlap_projection_can_be_turned_off(compressed):
    command = shear_command(compressed, compressed / "unprojected.h5", 10) + ["--overlap-allowance", "inf"]
    result = subprocess.run(command, capture_output=True, text=True)
    assert result.returncode == 0, result.stderr


def test_a_compression_out_of_wall_time_stops_with_a_checkpoint_and_resumes(compressed):
    output = compressed / "capped.h5"
    # a criterion never met (zero kinetic tolerance is refused, a tiny one is not)
    command = [str(PROGRAM), "compress", "-i", str(compressed / "deposit.h5"), "-o", str(output), "--threads", "1",
               "--kinetic-tolerance", "1e-30", "--max-wall-time", "0.5"]
    result = subprocess.run(command, capture_output=True, text=True)
    assert result.returncode == 1 and "stopped after" in result.stderr and "(--max-wall-time)" in result.stderr
    checkpoint = compressed / "capped.h5.checkpoint"
    assert checkpoint.exists() and not output.exists()
    first = inspected("--json", checkpoint)["checkpoint"]["steps"]
    again = subprocess.run(command, capture_output=True, text=True)
    assert again.returncode == 1 and "resuming from" in again.stderr
    # the rerun went on from where the first stopped
    assert inspected("--json", checkpoint)["checkpoint"]["steps"] > first > 0


@pytest.mark.parametrize("flags,message", [
    (["--particles", "0"], "--particles"),
    (["--fractions", "0.5", "0.2", "0.1"], "sum to 1"),
    (["--initial-solid-fraction", "0.45", "-n", "300"], "could not place"),
])
def test_deposit_refuses_bad_settings(tmp_path, flags, message):
    result = subprocess.run([PROGRAM, "deposit", "-o", tmp_path / "d.h5", *flags], capture_output=True, text=True)
    assert result.returncode != 0 and message in result.stderr
    assert not (tmp_path / "d.h5").exists()


def inspected(*args):
    result = subprocess.run([PROGRAM, "inspect", *map(str, args)], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout) if "--json" in args else result.stdout


def test_inspect_says_what_each_file_holds(compressed):
    deposit = inspected("--json", compressed / "deposit.h5")
    assert deposit["kind"] == "packing" and deposit["stage"]["name"] == "deposit"
    assert deposit["particles"] == deposit["spheres"] == 80 and deposit["provenance"]["seed"] == 4
    compress = inspected("--json", compressed / "compress.h5")
    with h5py.File(compressed / "compress.h5") as handle:
        report = json.loads(text(handle["stage"].attrs["report"]))
        physics_version = text(handle["provenance"].attrs["physics_version"])
    assert compress["stage"]["report"] == report and compress["provenance"]["physics_version"] == physics_version
    assert compress["solid_fraction"] == pytest.approx(report["solid_fraction"])
    assert compress["H_over_L"] == pytest.approx(report["H_over_L"])
    lines = inspected(compressed / "compress.h5")
    assert "kind: packing" in lines and f"  z: {report['z']:.6g}" in lines

    output = compressed / "inspected.h5"
    checkpoint = compressed / "inspected.h5.checkpoint"
    kill_after_first_checkpoint(shear_command(compressed, output, 0.1), checkpoint)
    halfway = inspected("--json", checkpoint)
    assert halfway["kind"] == "shear" and halfway["checkpoint"]["resumes_shear_at_step"] > 0
    resume(shear_command(compressed, output, 0.1), output, checkpoint)
    shear = inspected("--json", output)
    with h5py.File(output) as handle:
        rows = len(handle["series/time"])
        reached = handle["series/vertical_strain"][-1]
    assert "checkpoint" not in shear and shear["settings"]["max_strain"] == 0.03
    assert shear["series"]["rows"] == rows and shear["series"]["last"]["vertical_strain"] == reached >= 0.03
    assert [snapshot["target_strain"] for snapshot in shear["snapshots"]] == [0.02]
    assert shear["snapshots"][0]["contact_points"] > 0


def test_a_damaged_checkpoint_or_input_is_refused_or_rebuilt_never_used(compressed):
    output = compressed / "damaged.h5"
    checkpoint = compressed / "damaged.h5.checkpoint"
    kill_after_first_checkpoint(shear_command(compressed, output, 0.1), checkpoint)
    checkpoint.write_bytes(checkpoint.read_bytes()[: checkpoint.stat().st_size // 2])
    result = subprocess.run(shear_command(compressed, output, 0.1), capture_output=True, text=True)
    assert result.returncode == 1 and "the checkpoint cannot be read; delete" in result.stderr
    assert str(checkpoint) in result.stderr and checkpoint.exists() and not output.exists()
    # the workflow's way: the damaged checkpoint goes, saying so, and the run starts afresh
    result = subprocess.run(shear_command(compressed, output, 0.1) + ["--discard-stale-checkpoint"],
                            capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert "deleting" in result.stderr and "cannot be read" in result.stderr and output.exists()
    # a damaged input: named, with what to do
    damaged = compressed / "damaged-compress.h5"
    whole = (compressed / "compress.h5").read_bytes()
    damaged.write_bytes(whole[: len(whole) * 2 // 3])
    command = [str(PROGRAM), "shear", "-i", str(damaged), "-o", str(compressed / "never.h5"), "--max-strain", "0.001",
               "--snapshots", "0.001"]
    result = subprocess.run(command, capture_output=True, text=True)
    assert result.returncode == 1 and str(damaged) in result.stderr
    assert "delete the damaged file and rerun" in result.stderr
    assert not (compressed / "never.h5").exists()


def test_a_full_disk_stops_the_run_cleanly_and_it_resumes_once_space_is_back(compressed):
    import resource

    def small_files():  # every file the run writes may hold 40 kB: far less than a shear file
        resource.setrlimit(resource.RLIMIT_FSIZE, (40_000, 40_000))

    output = compressed / "full.h5"
    checkpoint = compressed / "full.h5.checkpoint"
    kill_after_first_checkpoint(shear_command(compressed, output, 0.1), checkpoint)
    kept = checkpoint.read_bytes()
    result = subprocess.run(shear_command(compressed, output, 0.1), capture_output=True, text=True,
                            preexec_fn=small_files)
    assert result.returncode == 1, result.stderr
    assert "resuming from" in result.stderr and "cannot write (disk full or over the file-size limit?)" in result.stderr
    # no half file Snakemake could take as done, no temporary left, the checkpoint as it was
    assert not output.exists() and not list(compressed.glob(".full.h5*"))
    assert checkpoint.read_bytes() == kept
    resume(shear_command(compressed, output, 0.1), output, checkpoint)
    assert output.exists()


def test_the_subspace_steps_are_on_by_default_recorded_as_run_and_none_under_nncg(compressed):
    settings = {}
    for name, extra in (("default", []), ("plain", ["--subspace-every", "0"]),
                        ("other", ["--subspace-every", "25", "--subspace-iterations", "7"]),
                        ("nncg", ["--sweep-method", "nncg"])):
        output = compressed / f"{name}.h5"
        subprocess.run([str(PROGRAM), "shear", "-i", str(compressed / "compress.h5"), "-o", str(output),
                        "--max-strain", "0.005", "--snapshots", "0.005", "--threads", "1", *extra],
                       check=True, capture_output=True)
        with h5py.File(output) as handle:
            settings[name] = json.loads(text(handle.attrs["settings"]))
    assert settings["default"]["subspace_every"] == 10 and settings["default"]["subspace_iterations"] == 10
    assert settings["plain"]["subspace_every"] == 0
    assert settings["other"]["subspace_every"] == 25 and settings["other"]["subspace_iterations"] == 7
    # nncg takes no subspace step: the settings say what ran
    assert settings["nncg"]["subspace_every"] == 0 and settings["nncg"]["sweep_method"] == "nncg"
