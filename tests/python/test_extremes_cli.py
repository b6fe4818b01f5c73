"""`polyshear extremes` as the workflow runs it: the table's columns, its provenance
head, its Markdown twin, and a clear error for an unknown scene."""
import pandas as pd
from outputs import provenance_of_csv

COLUMNS = ["scene", "parameter", "value", "bodies", "steps", "finished", "nan", "max_overlap_over_d",
           "settled_overlap_over_d", "resting_overlap_over_d", "energy_drift", "stress_residual", "sweeps_median", "sweeps_max", "unconverged_fraction", "wall_s",
           "note"]


def test_selected_scenes_make_one_row_each(polyshear, tmp_path):
    result = polyshear("extremes", "--only", "simple_cubic", "rest_pyramid", "--steps-scale", 0.01,
                       "-o", tmp_path / "x.csv", "--markdown", tmp_path / "x.md")
    assert "simple_cubic" in result.stderr and "rest_pyramid" in result.stderr  # progress lines
    table = pd.read_csv(tmp_path / "x.csv", comment="#")
    assert list(table.columns) == COLUMNS
    assert list(table.scene) == ["simple_cubic", "rest_pyramid"]
    assert table.finished.all() and not table.nan.any()
    assert list(table.steps) == [8, 1000]  # at least 8 steps; 1e5 x 0.01
    assert (table.max_overlap_over_d < 1e-5).all() and (table.stress_residual < 1e-3).all()
    assert "--only simple_cubic rest_pyramid" in provenance_of_csv(tmp_path / "x.csv")["command"]
    markdown = (tmp_path / "x.md").read_text()
    assert "| scene | parameter |" in markdown and "| rest_pyramid | steps |" in markdown


def test_an_unknown_scene_is_refused_and_writes_nothing(polyshear, tmp_path):
    result = polyshear("extremes", "--only", "cubes", "-o", tmp_path / "x.csv", check=False)
    assert result.returncode == 1
    assert "no scene named 'cubes'" in result.stderr
    assert not (tmp_path / "x.csv").exists()


def test_the_sweep_method_is_a_flag_and_recorded(polyshear, tmp_path):
    result = polyshear("extremes", "--only", "friction", "--steps-scale", 0.01, "--sweep-method", "nncg",
                       "-o", tmp_path / "x.csv")
    table = pd.read_csv(tmp_path / "x.csv", comment="#")
    assert table.finished.all() and not table.nan.any()
    assert "--sweep-method nncg" in provenance_of_csv(tmp_path / "x.csv")["command"]
    refused = polyshear("extremes", "--sweep-method", "sor", "-o", tmp_path / "y.csv", check=False)
    assert refused.returncode != 0 and "sweep-method" in refused.stderr
    assert not (tmp_path / "y.csv").exists()


def test_the_subspace_steps_are_flags_recorded_and_on_by_default(polyshear, tmp_path):
    polyshear("extremes", "--only", "friction", "--steps-scale", 0.01, "--subspace-every", 5,
              "--subspace-iterations", 4, "-o", tmp_path / "x.csv")
    table = pd.read_csv(tmp_path / "x.csv", comment="#")
    assert table.finished.all() and not table.nan.any()
    assert "--subspace-every 5 --subspace-iterations 4" in provenance_of_csv(tmp_path / "x.csv")["command"]
    assert "--subspace-every INT:in [0, 1e+08]=10" in polyshear("extremes", "--help").stdout


def test_the_seed_is_a_flag_and_recorded(polyshear, tmp_path):
    rows = {}
    for seed in (2009, 7):
        polyshear("extremes", "--only", "needle", "--steps-scale", 0.01, "--seed", seed, "-o", tmp_path / f"{seed}.csv")
        assert provenance_of_csv(tmp_path / f"{seed}.csv")["seed"] == str(seed)
        rows[seed] = pd.read_csv(tmp_path / f"{seed}.csv", comment="#").iloc[0]
    # another deposit: the same scene, its measures those of another trajectory
    assert rows[7].max_overlap_over_d != rows[2009].max_overlap_over_d
    default = polyshear("extremes", "--only", "needle", "--steps-scale", 0.01, "-o", tmp_path / "default.csv")
    assert provenance_of_csv(tmp_path / "default.csv")["seed"] == "2009"
