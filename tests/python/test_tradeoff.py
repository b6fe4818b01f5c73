"""The trade study: its table on synthetic runs with known answers, its Pareto figure,
failed runs as rows of their own, the stages that record a failure, the physics
presets and the schema's checks of the tradeoff section."""
import json
import sys

import h5py
import numpy as np
import pandas as pd
import pytest
import yaml
from conftest import ROOT, run_snakemake
from snakemake.utils import validate

import pareto_figure
import tradeoff_stage
import tradeoff_table
from config_check import check_config, config_problems, preset_physics
from tradeoff_runs import TradeoffRuns, keep_wall_stress_cap

SCHEMA = ROOT / "workflow" / "schemas" / "config.schema.yaml"
HEADER = "# polyshear 0.1.0 (git abc)\n# seed: 3\n"


def series_table(critical_q_over_p, rows=41, steps_per_row=1):
    """q/p rises linearly to 2 x its critical value at eps_q = 0.01, then sits on the
    critical value from eps_q = 0.02 on (the last quarter of the test, to 0.04); the
    internal stress exceeds the walls' by 2 % of p along z."""
    epsq = np.linspace(0, 0.04, rows)
    q_over_p = np.where(epsq <= 0.01, 200 * critical_q_over_p * epsq,
                        np.where(epsq < 0.02, 2 * critical_q_over_p, critical_q_over_p))
    p = np.full(rows, 1e4)
    return pd.DataFrame({
        "step": np.arange(rows) * steps_per_row, "epsq": epsq, "epsp": -0.1 * epsq, "p": p, "q_over_p": q_over_p,
        "z": np.linspace(4.0, 3.5, rows), "sweeps": np.r_[np.full(rows - 10, 7), np.full(10, 50)],
        "sxx": p, "syy": p, "szz": 1.02 * p, "wall_sxx": p, "wall_syy": p, "wall_szz": p})


def snapshots_table(a):
    return pd.DataFrame({"snapshot": [0], "epsq": [0.04], "a": [a], "a_n": [0.2], "a_t": [0.05]})


def shear_file(path, gaps, diameters):
    with h5py.File(path, "w") as handle:
        handle.attrs["polyshear_kind"] = "shear"
        handle.create_group("provenance").attrs["git_commit"] = "abc"
        handle.create_group("snapshots").attrs["count"] = 1
        handle["snapshots/000/contacts/gap"] = np.asarray(gaps, dtype=float)
        handle["snapshots/000/particles/diameter"] = np.asarray(diameters, dtype=float)
    return path


def packing_file(path, steps):
    with h5py.File(path, "w") as handle:
        handle.attrs["polyshear_kind"] = "packing"
        handle.create_group("stage").attrs["steps"] = steps
    return path


def benchmark(path, seconds):
    path.write_text(f"s\th:m:s\tmax_rss\n{seconds}\t0:00:{seconds}\t10.0\n")
    return path


def run_arguments(tmp_path, name, sample, knob, value, seed, critical_q_over_p, a=0.1,
                  gaps=(0.0, -0.001, -0.003), compress_s=3.0, shear_s=1.0):
    """The --run arguments of one synthetic run: 10 particles of d = 0.1, compression 960 steps;
    its status '-' (finished)."""
    folder = tmp_path / name
    folder.mkdir()
    series = folder / "series.csv"
    series.write_text(HEADER + series_table(critical_q_over_p).to_csv(index=False))
    snapshots = folder / "snapshots.csv"
    snapshots.write_text(HEADER + snapshots_table(a).to_csv(index=False))
    return ["--run", sample, knob, value, seed, "-", series, snapshots,
            shear_file(folder / "shear.h5", gaps, np.full(10, 0.1)), packing_file(folder / "compress.h5", 960),
            benchmark(folder / "compress.tsv", compress_s), benchmark(folder / "shear.tsv", shear_s)]


FAILURE = "polyshear: error: no equilibrium after 60 s of simulated time (kinetic 3.1e-02, stress mismatch 4.20%)"


def failed_run_arguments(tmp_path, name, sample, knob, value, seed, stage="compress", reason=FAILURE):
    """The --run arguments of a run whose stage failed: its status file, and none of its files."""
    folder = tmp_path / name
    folder.mkdir()
    status = folder / "analyze.status"
    status.write_text(json.dumps({"finished": False, "stage": stage, "exit_status": 1, "reason": reason}))
    return ["--run", sample, knob, value, seed, status, *(folder / f"absent-{index}" for index in range(6))]


def build_table(tmp_path, *runs):
    arguments = [str(argument) for run in runs for argument in run]
    tradeoff_table.main(arguments + ["--study", "t", "--csv", str(tmp_path / "tradeoff.csv"),
                                     "--effects", str(tmp_path / "effects.csv"),
                                     "--markdown", str(tmp_path / "tradeoff.md")])
    return pd.read_csv(tmp_path / "tradeoff.csv", comment="#", keep_default_na=False)


def tables(tmp_path):
    """The run table and the knob effects build_table wrote, as pareto_figure.py reads them."""
    return [str(tmp_path / "tradeoff.csv"), str(tmp_path / "effects.csv")]


def reference_and_variants(tmp_path):
    """Reference q/p 0.30 and 0.32 (mean 0.31, spread 0.01414); the default at 0.31
    (error 0), a dt run at 0.32 (error 0.01, within the spread) and a fast preset at
    0.40 (error 0.09)."""
    return build_table(
        tmp_path,
        run_arguments(tmp_path, "r1", "S2", "reference", "", 1, 0.30, a=0.10),
        run_arguments(tmp_path, "r2", "S2", "reference", "", 2, 0.32, a=0.12),
        run_arguments(tmp_path, "default", "S2", "default", "", 1, 0.31, a=0.11),
        run_arguments(tmp_path, "dt", "S2", "dt", "0.001", 1, 0.32, a=0.11, compress_s=1.5, shear_s=0.5),
        run_arguments(tmp_path, "fast", "S2", "preset", "fast", 1, 0.40, a=0.2, gaps=(-0.02,)))


def test_table_errors_against_the_reference_mean(tmp_path):
    table = reference_and_variants(tmp_path).set_index("knob")
    assert table.loc["dt", "critical_q_over_p"] == pytest.approx(0.32)
    assert table.loc["dt", "critical_q_over_p_error"] == pytest.approx(0.01)
    assert table.loc["default", "critical_q_over_p_error"] == pytest.approx(0.0, abs=1e-12)
    assert table.loc["preset", "critical_q_over_p_error"] == pytest.approx(0.09)
    assert table.loc["dt", "critical_q_over_p_noise"] == pytest.approx(0.02 / np.sqrt(2))
    assert table.loc["dt", "peak_q_over_p"] == pytest.approx(0.64)
    assert table.loc["dt", "a_error"] == pytest.approx(0.0)
    assert table.loc["preset", "a_error"] == pytest.approx(0.09)


def test_below_noise_flag(tmp_path):
    table = reference_and_variants(tmp_path).set_index("knob")
    assert table.loc["dt", "critical_q_over_p_below_noise"] == "yes"
    assert table.loc["preset", "critical_q_over_p_below_noise"] == "no"
    # z, eps_p and the stress balance are the same in every run: zero error, zero spread, below noise
    assert table.loc["preset", "z_end_error"] == pytest.approx(0.0)
    assert table.loc["preset", "z_end_below_noise"] == "yes"


def test_table_cost_overlaps_and_stress_mismatch(tmp_path):
    table = reference_and_variants(tmp_path).set_index("knob")
    dt = table.loc["dt"]
    assert dt["wall_s"] == pytest.approx(2.0)
    # 10 particles x (960 compression + 40 shear steps) over 2 s
    assert dt["particle_steps_per_s"] == pytest.approx(5000)
    assert dt["median_sweeps"] == 7
    # overlaps 0, 1 and 3 mm over d = 0.1 m
    assert dt["mean_overlap_over_d"] == pytest.approx(0.04 / 3)
    assert dt["max_overlap_over_d"] == pytest.approx(0.03)
    assert table.loc["preset", "max_overlap_over_d"] == pytest.approx(0.2)
    assert dt["stress_mismatch"] == pytest.approx(0.02)
    assert dt["z_end"] == pytest.approx(3.5)
    assert dt["epsp_end"] == pytest.approx(-0.004)
    markdown = (tmp_path / "tradeoff.md").read_text()
    assert "| S2 | dt | 0.001 | 1 |" in markdown and "(+0.01 ~)" in markdown and "(+0.09)" in markdown


def test_table_needs_two_reference_seeds(tmp_path):
    with pytest.raises(SystemExit, match="sample S2: 1 reference run"):
        build_table(tmp_path, run_arguments(tmp_path, "r1", "S2", "reference", "", 1, 0.30),
                    run_arguments(tmp_path, "dt", "S2", "dt", "0.001", 1, 0.32))


def test_table_names_a_missing_column(tmp_path):
    arguments = run_arguments(tmp_path, "r1", "S2", "reference", "", 1, 0.30)
    series = arguments[6]
    series.write_text(HEADER + series_table(0.3).drop(columns="sweeps").to_csv(index=False))
    with pytest.raises(SystemExit, match=r"series.csv: missing columns \['sweeps'\]"):
        build_table(tmp_path, arguments, run_arguments(tmp_path, "r2", "S2", "reference", "", 2, 0.32))


def test_pareto_figure_writes_png_and_pdf(tmp_path):
    reference_and_variants(tmp_path)
    png, pdf = tmp_path / "pareto.png", tmp_path / "pareto.pdf"
    pareto_figure.main([*tables(tmp_path), "--dpi", "60", "--output", str(png), "--output", str(pdf)])
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert pdf.read_bytes()[:5] == b"%PDF-"


def test_a_failed_run_is_a_row_with_its_reason_and_the_table_and_figure_are_written(tmp_path):
    table = build_table(
        tmp_path,
        run_arguments(tmp_path, "r1", "S2", "reference", "", 1, 0.30, a=0.10),
        run_arguments(tmp_path, "r2", "S2", "reference", "", 2, 0.32, a=0.12),
        failed_run_arguments(tmp_path, "dt", "S2", "dt", "0.001", 1),
        run_arguments(tmp_path, "fast", "S2", "preset", "fast", 1, 0.40, a=0.2, gaps=(-0.02,)))
    assert list(table.columns[:6]) == ["sample", "knob", "value", "seed", "finished", "reason"]
    failed = table.set_index("knob").loc["dt"]
    assert failed["finished"] == "no"
    assert failed["reason"] == f"compress: exit status 1: {FAILURE}"
    assert all(failed[name] == "" for name in tradeoff_table.COST + tradeoff_table.METRICS
               + ["critical_q_over_p_error", "critical_q_over_p_noise", "critical_q_over_p_below_noise"])
    # the others as without it: the preset's error against the two references
    finished = table[table.finished == "yes"].set_index("knob")
    assert list(finished.index) == ["reference", "reference", "preset"]
    assert float(finished.loc["preset", "critical_q_over_p_error"]) == pytest.approx(0.09)
    markdown = (tmp_path / "tradeoff.md").read_text()
    assert "1 of the 4 runs did not finish" in markdown
    assert f"| S2 | dt | 0.001 | 1 |  |  |  | did not finish: compress: exit status 1: {FAILURE} |" in markdown
    png = tmp_path / "pareto.png"
    pareto_figure.main([*tables(tmp_path), "--dpi", "50", "--output", str(png)])
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def read_effects(tmp_path):
    effects = pd.read_csv(tmp_path / "effects.csv", comment="#")
    effects["value"] = effects["value"].fillna("").astype(str)
    return effects


def test_the_pareto_figure_leaves_out_the_runs_that_did_not_finish(tmp_path):
    reference_and_variants(tmp_path)
    table, effects = pd.read_csv(tmp_path / "tradeoff.csv", comment="#"), read_effects(tmp_path)
    figure = pareto_figure.pareto_figure(table, effects)
    assert "did not finish" not in figure.axes[0].get_title()
    drawn = sum(len(line.get_xdata()) for line in figure.axes[0].lines)
    table.loc[table.knob == "dt", "finished"] = "no"
    table.loc[table.knob == "dt", ["wall_s", "critical_q_over_p_error"]] = np.nan
    effects.loc[effects.knob == "dt", ["wall_s", "critical_q_over_p_effect"]] = np.nan
    figure = pareto_figure.pareto_figure(table, effects)
    assert figure.axes[0].get_title().endswith("1 run did not finish, not drawn")
    assert sum(len(line.get_xdata()) for line in figure.axes[0].lines) == drawn - 1


def test_a_failed_reference_leaves_the_errors_empty_and_says_so(tmp_path):
    table = build_table(
        tmp_path,
        run_arguments(tmp_path, "r1", "S2", "reference", "", 1, 0.30),
        failed_run_arguments(tmp_path, "r2", "S2", "reference", "", 2, stage="shear", reason="killed"),
        run_arguments(tmp_path, "dt", "S2", "dt", "0.001", 1, 0.32))
    assert list(table.finished) == ["yes", "no", "yes"]
    assert (table.critical_q_over_p_error == "").all() and float(table.critical_q_over_p[2]) == pytest.approx(0.32)
    markdown = (tmp_path / "tradeoff.md").read_text()
    assert "S2: no errors: 1 of its 2 reference runs finished" in markdown
    png = tmp_path / "pareto.png"
    pareto_figure.main([*tables(tmp_path), "--dpi", "50", "--output", str(png)])
    assert png.is_file()


def test_the_rule_passes_statuses_and_costs_from_its_input_and_the_data_files_from_its_params(tmp_path):
    from types import SimpleNamespace
    runs = [run_arguments(tmp_path, "r1", "S2", "reference", "", 1, 0.30),
            run_arguments(tmp_path, "r2", "S2", "reference", "", 2, 0.32),
            failed_run_arguments(tmp_path, "dt", "S2", "dt", "0.001", 1)]
    for run in runs[:2]:  # the finished runs' statuses, as tradeoff_stage.py writes them
        run[5] = run[7].parent / "analyze.status"
        run[5].write_text('{"finished": true, "stage": "analyze"}\n')
    column = lambda index: [str(run[index]) for run in runs]  # noqa: E731
    rule = SimpleNamespace(
        input=SimpleNamespace(status=column(5), compress_cost=column(10), shear_cost=column(11)),
        params=SimpleNamespace(rows=[run[1:5] for run in runs], series=column(6), snapshots=column(7),
                               shear=column(8), packing=column(9), study="t", critical_fraction=0.75),
        output=SimpleNamespace(csv=str(tmp_path / "tradeoff.csv"), effects=str(tmp_path / "effects.csv"),
                               markdown=str(tmp_path / "tradeoff.md")))
    tradeoff_table.main([str(argument) for argument in tradeoff_table.from_snakemake(rule)])
    table = pd.read_csv(tmp_path / "tradeoff.csv", comment="#", keep_default_na=False)
    assert list(table.finished) == ["yes", "yes", "no"] and float(table.wall_s[0]) == 4


def stage(tmp_path, name, script, *after):
    """Runs tradeoff_stage.py's main on a shell script; returns the status it wrote and the log."""
    status, log = tmp_path / f"{name}.status", tmp_path / f"{name}.log"
    arguments = ["--stage", name, "--status", str(status), "--log", str(log)]
    for path in after:
        arguments += ["--after", str(path)]
    tradeoff_stage.main(arguments + ["--", "/bin/sh", "-c", script])
    return json.loads(status.read_text()), log.read_text()


def test_a_stage_records_its_failure_and_the_last_line_of_its_log(tmp_path):
    status, log = stage(tmp_path, "compress", "echo step 1; echo 'polyshear: error: no equilibrium' >&2; exit 3")
    assert status == {"finished": False, "stage": "compress", "exit_status": 3,
                      "reason": "polyshear: error: no equilibrium"}
    assert log == "step 1\npolyshear: error: no equilibrium\n"
    assert stage(tmp_path, "killed", "kill -9 $$")[0]["exit_status"] == -9
    # a command-line error's reason is the error, not the parser's trailer after it
    status, _ = stage(tmp_path, "flags", "echo '--input: File does not exist: x.h5'; "
                                         "echo 'Run with --help for more information.'; exit 105")
    assert status["reason"] == "--input: File does not exist: x.h5"


def test_a_stage_clears_the_temporary_a_killed_status_writer_left(tmp_path):
    stale = tmp_path / ".shear.status.tmp-99999"
    stale.write_text("half")
    status, _ = stage(tmp_path, "shear", "exit 0")
    assert status == {"finished": True, "stage": "shear"}
    assert not stale.exists()


def test_a_command_that_cannot_start_stops_the_stage(tmp_path):
    with pytest.raises(SystemExit, match="cannot run build/no-such-program"):
        tradeoff_stage.main(["--stage", "compress", "--status", str(tmp_path / "s"), "--log", str(tmp_path / "l"),
                             "--", "build/no-such-program", "compress"])
    assert not (tmp_path / "s").exists()


def test_a_stage_after_an_unfinished_one_does_not_run_and_passes_its_status_on(tmp_path):
    failed, _ = stage(tmp_path, "compress", "echo 'polyshear: error: boom' >&2; exit 1")
    marker = tmp_path / "ran"
    status, log = stage(tmp_path, "shear", f"touch {marker}", tmp_path / "compress.status")
    assert status == failed and not marker.exists()
    assert log == "not run: compress did not finish: polyshear: error: boom\n"
    finished, _ = stage(tmp_path, "series", "true")
    assert finished == {"finished": True, "stage": "series"}
    status, _ = stage(tmp_path, "analyze", f"touch {marker}", tmp_path / "series.status", tmp_path / "shear.status")
    assert status == failed and not marker.exists()  # the first unfinished one's status
    ran, _ = stage(tmp_path, "again", f"touch {marker}", tmp_path / "series.status")
    assert ran == {"finished": True, "stage": "again"} and marker.exists()


def test_the_trade_studys_stages_record_failures_and_the_studys_own_do_not():
    result = run_snakemake("-n", "-p", "--forceall", "--configfile", "config/smoke.yaml", "--config",
                           "study=pytest-stages", "--", "results/pytest-stages/tradeoff/tradeoff.csv",
                           "results/pytest-stages/S2/shear.h5")
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    runs = [line for line in lines if "build/polyshear compress " in line or "build/polyshear shear " in line
            or "build/polyshear export " in line or "build/polyshear analyze " in line]
    tradeoff = [line for line in runs if "/tradeoff/" in line]
    own = [line for line in runs if "/tradeoff/" not in line]
    assert len(tradeoff) >= 4 * 4 and len(own) == 2
    assert all(line.startswith(f"{sys.executable} ") and "tradeoff_stage.py --stage " in line for line in tradeoff)
    assert all("tradeoff_stage.py" not in line for line in own)
    table = lines[lines.index(next(line for line in lines if line.startswith("rule tradeoff_table:"))) + 1]
    assert "analyze.status" in table and "series.csv" not in table


def resolved_presets(config):
    """The physics of each preset, as common.smk resolves them (config is filled in place)."""
    check_config(config, SCHEMA)
    explicit = dict(config.get("physics", {}))
    validate(config, str(SCHEMA))
    return preset_physics(config, explicit)


def test_preset_lays_over_defaults_and_explicit_keys_win():
    presets = resolved_presets({"study": "t", "physics_preset": "fast", "physics": {"dt": 1.0e-3}})
    fast = presets["fast"]
    assert fast["dt"] == 1.0e-3  # written under physics: wins over the preset's 5e-4
    assert fast["tolerance"] == 1.0e-3 and fast["max_sweeps"] == 200  # the preset's
    assert fast["friction"] == 0.5  # the schema's default
    assert presets["balanced"]["tolerance"] == 1.666e-4 and presets["balanced"]["dt"] == 1.0e-3


def test_preset_reaches_the_programs_flags(tmp_path):
    path = tmp_path / "preset.yaml"
    path.write_text(yaml.safe_dump({"study": "pytest-preset", "physics_preset": "accurate",
                                    "physics": {"max_sweeps": 777}}))
    result = run_snakemake("-n", "-p", "results/pytest-preset/S2/compress.h5", "--configfile", path)
    assert result.returncode == 0, result.stderr
    command = next(line for line in result.stdout.splitlines() if " compress -i " in line)
    assert "--dt 0.0001 " in command and "--tolerance 1e-05 " in command and "--max-sweeps 777 " in command


BAD_TRADEOFF = [
    ({"tradeoff": {"knobs": {"dt": [-1.0e-4]}}}, "tradeoff.knobs.dt.0 = -0.0001: must be > 0 (time step in s"),
    ({"tradeoff": {"knobs": {"face_points": [2]}}}, "tradeoff.knobs.face_points.0 = 2: must be one of [0, 1, 3, 4]"),
    ({"tradeoff": {"seeds": [1]}}, "tradeoff.seeds = [1]: must have at least 2 items"),
    ({"tradeoff": {"seeds": [3, 3]}}, "tradeoff.seeds = [3, 3]: must not repeat a value"),
    ({"tradeoff": {"reference": {"tolerance": 2}}}, "tradeoff.reference.tolerance = 2: must be <= 1"),
    ({"tradeoff": {"presets": {"fast": {"friction": 0.1}}}},
     "unknown key 'friction' in 'tradeoff.presets.fast'; allowed keys: dt, face_points, margin"),
    ({"tradeoff": {"particles": {"S1": 40}, "knobs": {"particles": [0.1]}}},
     "tradeoff.knobs.particles: 0.1 x tradeoff.particles.S1 = 40 gives 4 particles; at least 10"),
    ({"physics_preset": "quick"}, "physics_preset = 'quick': must be one of ['fast', 'balanced', 'accurate']"),
    ({"tradeoff": {"seeds": [1, 2], "knob_seeds": 3}}, "tradeoff.knob_seeds: 3 is more than the 2 tradeoff.seeds"),
    ({"tradeoff": {"knob_seeds": 0}}, "tradeoff.knob_seeds = 0: must be >= 1"),
]


@pytest.mark.parametrize("config,message", BAD_TRADEOFF, ids=[m.split(":")[0][:40] for _, m in BAD_TRADEOFF])
def test_schema_rejects_bad_tradeoff_values(config, message):
    problems = config_problems({"study": "t", **config}, SCHEMA)
    assert any(message in problem for problem in problems), problems


def test_bad_tradeoff_value_stops_the_workflow(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump({"study": "t", "tradeoff": {"max_strain": 0}}))
    result = run_snakemake("-n", "--configfile", path)
    assert result.returncode != 0
    assert "tradeoff.max_strain = 0: must be > 0" in result.stdout + result.stderr


def test_runs_share_settings_and_skip_what_a_sample_lacks():
    config = {"study": "t", "tradeoff": {"seeds": [4, 5], "particles": {"S1": 40, "S2": 80},
                                         "knobs": {"dt": [2.0e-4, 1.0e-3], "face_points": [1], "particles": [0.5],
                                                   "tolerance": [], "max_sweeps": [], "theta": [], "margin": [],
                                                   "velocity": []}}}
    presets = resolved_presets(config)
    runs = TradeoffRuns(config, presets, ["S1", "S2"], ["S1"])
    by_sample = {sample: [(row["knob"], row["value"], row["seed"], row["run"]) for row in runs.rows
                          if row["sample"] == sample] for sample in ("S1", "S2")}
    # dt at its default value and the balanced preset read the default run
    assert ("dt", 2.0e-4, 4, "default") in by_sample["S2"] and ("preset", "balanced", 4, "default") in by_sample["S2"]
    # a longer step keeps the walls' stress cap: the speed limit scales with it
    assert ("dt", 1.0e-3, 4, "dt=0.001_wall_speed_limit=1.25") in by_sample["S2"]
    assert ("preset", "fast", 4, "dt=0.0005_max_sweeps=200_tolerance=0.001_wall_speed_limit=0.625") in by_sample["S2"]
    # face points: polyhedra only; particles: every seed, at half the size
    assert [row for row in by_sample["S2"] if row[0] == "face_points"] == []
    assert ("face_points", 1, 4, "face_points=1") in by_sample["S1"]
    assert [row for row in by_sample["S1"] if row[0] == "particles"] == [
        ("particles", 20, 4, "particles=20"), ("particles", 20, 5, "particles=20")]
    assert [row[2] for row in by_sample["S1"] if row[0] == "reference"] == [4, 5]
    assert [row for row in by_sample["S1"] if row[0] == "default"] == [("default", "", 4, "default")]
    assert runs.physics("S1", "dt=0.001_wall_speed_limit=1.25")["dt"] == 1.0e-3 and runs.particles("S1", "particles=20") == 20
    assert runs.shear("S2", "default") == dict(velocity=0.1, max_strain=0.05, snapshots=[0.05], series_every=1)


def test_a_longer_step_scales_the_wall_speed_limit_and_nothing_else():
    default = {"dt": 2.0e-4, "wall_speed_limit": 0.25}
    assert keep_wall_stress_cap({"dt": 1.0e-3, "wall_speed_limit": 0.25}, default)["wall_speed_limit"] == 1.25
    assert keep_wall_stress_cap({"dt": 1.0e-4, "wall_speed_limit": 0.25}, default)["wall_speed_limit"] == 0.25
    # a variant that sets its own limit keeps it
    assert keep_wall_stress_cap({"dt": 1.0e-3, "wall_speed_limit": 0.3}, default)["wall_speed_limit"] == 0.3


def test_the_pareto_figure_names_a_table_without_its_finished_column(tmp_path):
    reference_and_variants(tmp_path)
    table = pd.read_csv(tmp_path / "tradeoff.csv", comment="#").drop(columns="finished")
    table.to_csv(tmp_path / "old.csv", index=False)
    with pytest.raises(SystemExit, match=r"old.csv: missing columns \['finished'\]"):
        pareto_figure.main([str(tmp_path / "old.csv"), str(tmp_path / "effects.csv"),
                            "--output", str(tmp_path / "pareto.png")])


def test_knob_seeds_run_every_knob_the_default_and_the_presets_on_the_first_seeds():
    config = {"study": "t", "tradeoff": {"seeds": [4, 5, 6], "knob_seeds": 2, "particles": {"S1": 40, "S2": 80},
                                         "knobs": {"dt": [1.0e-3], "face_points": [], "particles": [0.5],
                                                   "tolerance": [], "max_sweeps": [], "theta": [], "margin": [],
                                                   "velocity": []}}}
    runs = TradeoffRuns(config, resolved_presets(config), ["S2"], [])
    seeds = lambda knob: [row["seed"] for row in runs.rows if row["knob"] == knob]  # noqa: E731
    assert seeds("reference") == [4, 5, 6] and seeds("particles") == [4, 5, 6]
    assert seeds("default") == [4, 5] and seeds("dt") == [4, 5]
    assert seeds("preset") == [4, 5, 4, 5, 4, 5]  # fast, balanced, accurate


# t(0.975, 2), from a printed table of Student's distribution
T_975_2 = 4.3027


def three_seed_study(tmp_path):
    """References at q/p 0.30, 0.32, 0.34 (spread 0.02) on seeds 1-3; the default at
    the references' values; dt shifted by +0.029, +0.030, +0.031 (resolved),
    tolerance by +0.009, +0.010, +0.011 (within the spread: not resolved), margin by
    +0.05, -0.01, +0.02 (its interval holds 0) and velocity by +0.030, +0.032, +0.034."""
    shifts = {"dt": (0.029, 0.030, 0.031), "tolerance": (0.009, 0.010, 0.011), "margin": (0.05, -0.01, 0.02),
              "velocity": (0.030, 0.032, 0.034)}
    costs = {"default": 3.0, "dt": 1.0, "tolerance": 2.0, "margin": 0.5, "velocity": 1.5}
    runs = []
    for seed, reference in zip((1, 2, 3), (0.30, 0.32, 0.34)):
        runs.append(run_arguments(tmp_path, f"r{seed}", "S2", "reference", "", seed, reference, shear_s=20.0))
        runs.append(run_arguments(tmp_path, f"d{seed}", "S2", "default", "", seed, reference, shear_s=costs["default"]))
        for knob, shift in shifts.items():
            runs.append(run_arguments(tmp_path, f"{knob}{seed}", "S2", knob, "1", seed, reference + shift[seed - 1],
                                      compress_s=0.0, shear_s=costs[knob]))
    build_table(tmp_path, *runs)
    return pd.read_csv(tmp_path / "effects.csv", comment="#", keep_default_na=False).set_index("knob")


def test_knob_effects_pair_by_seed_and_resolve_only_beyond_the_interval_and_the_spread(tmp_path):
    effects = three_seed_study(tmp_path)
    assert "reference" not in effects.index
    dt = effects.loc["dt"]
    assert int(dt["seeds"]) == 3 and float(dt["critical_q_over_p_effect"]) == pytest.approx(0.03)
    assert float(dt["critical_q_over_p_ci"]) == pytest.approx(T_975_2 * 0.001 / np.sqrt(3), rel=1e-4)
    assert dt["critical_q_over_p_resolved"] == "yes"
    # its interval excludes 0, but the effect is below the reference's own spread over seeds (0.02)
    assert effects.loc["tolerance", "critical_q_over_p_resolved"] == "no"
    margin = effects.loc["margin"]
    assert float(margin["critical_q_over_p_effect"]) == pytest.approx(0.02)
    assert float(margin["critical_q_over_p_ci"]) == pytest.approx(T_975_2 * 0.03 / np.sqrt(3), rel=1e-4)
    assert margin["critical_q_over_p_resolved"] == "no"
    velocity = effects.loc["velocity"]
    assert float(velocity["critical_q_over_p_ci"]) == pytest.approx(T_975_2 * 0.002 / np.sqrt(3), rel=1e-4)
    assert velocity["critical_q_over_p_resolved"] == "yes"
    # the peak doubles the critical value, so its effects double; z is the same everywhere: no effect
    assert float(dt["peak_q_over_p_effect"]) == pytest.approx(0.06)
    assert float(dt["z_end_effect"]) == 0 and dt["z_end_resolved"] == "no"
    assert float(dt["wall_s"]) == pytest.approx(1.0) and float(effects.loc["default", "wall_s"]) == pytest.approx(6.0)


def test_the_answer_names_the_cheapest_setting_within_each_bound(tmp_path):
    three_seed_study(tmp_path)
    markdown = (tmp_path / "tradeoff.md").read_text()
    answer = markdown.split("## Knob effects")[0]
    # within 0.005 only the default (effect 0 ± 0, 6 s); within 0.02 the 2 s tolerance run
    # (0.01 + 0.0025); within 0.05 the 1 s dt run (0.03 + 0.0025), not the 1.5 s velocity one
    assert "| S2 | 0.005 | default | +0 ± 0 | 6 | 1 |" in answer
    assert "| S2 | 0.02 | tolerance = 1 | +0.01 ± 0.0025 | 2 | 0.33 |" in answer
    assert "| S2 | 0.05 | dt = 1 | +0.03 ± 0.0025 | 1 | 0.17 |" in answer
    # the margin knob is the cheapest, but its interval reaches 0.094: never named
    assert "margin" not in answer
    assert "**+0.03 ± 0.0025**" in markdown


def test_effects_from_one_seed_have_no_interval_and_the_answer_says_so(tmp_path):
    reference_and_variants(tmp_path)
    effects = pd.read_csv(tmp_path / "effects.csv", comment="#", keep_default_na=False).set_index("knob")
    assert float(effects.loc["dt", "critical_q_over_p_effect"]) == pytest.approx(0.32 - 0.30)
    assert effects.loc["dt", "critical_q_over_p_ci"] == "" and effects.loc["dt", "critical_q_over_p_resolved"] == ""
    markdown = (tmp_path / "tradeoff.md").read_text()
    assert "| S2 | 0.05 | no setting measured (run the reference's settings) |" in markdown
    assert "no effect has an interval" in markdown
