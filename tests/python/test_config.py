"""A wrong config stops before any rule runs, with a line naming the key and the range."""
import pytest
import yaml
from conftest import ROOT, run_snakemake

BAD_CONFIGS = [
    ({"study": "t", "shapes": {"count": -5}}, "shapes.count = -5: must be >= 1 (number of shapes in the library"),
    ({"study": "t", "shapes": {"elongation": [0.5, 1.5]}}, "shapes.elongation.1 = 1.5: must be <= 1"),
    ({"study": "t", "shapes": {"cuont": 10}}, "unknown key 'cuont' (did you mean 'count'?) in 'shapes'"),
    ({"study": "t", "seed": "abc"}, "seed = 'abc': must be of type integer"),
    ({"study": "t", "shapes": {"min_vertices": 30, "max_vertices": 10}},
     "shapes.min_vertices = 30 exceeds shapes.max_vertices = 10"),
    ({"study": "t", "shapes": {"mean_vertices": 50}}, "shapes.mean_vertices = 50: must lie in [8, 37]"),
    ({"study": "no spaces allowed"}, "study = 'no spaces allowed': must match"),
    ({"study": "t", "figures": {"dpi": 10}}, "figures.dpi = 10: must be >= 50"),
    ({"study": "t", "samples": {"S2": {"threads": 0}}}, "samples.S2.threads = 0: must be >= 1"),
    ({"study": "t", "threds": 2}, "unknown key 'threds' (did you mean 'threads'?) at the top level"),
    ({"shapes": {"count": 10}}, "'study' is a required property"),
    # the diameters left to their default (three classes)
    ({"study": "t", "deposit": {"fractions": [0.5, 0.5]}},
     "deposit.fractions has 2 entries but deposit.diameters has 3"),
    ({"study": "t", "shear": {"max_strain": 0.1}},
     "shear.snapshots [0.2, 0.3] lie beyond shear.max_strain = 0.1"),
    ({"study": "t", "shear": {"snapshots": [0.5]}}, "shear.snapshots [0.5] lie beyond shear.max_strain = 0.3"),
]


@pytest.mark.parametrize("config,message", BAD_CONFIGS, ids=[m.split(":")[0][:40] for _, m in BAD_CONFIGS])
def test_bad_config_stops_with_its_message(tmp_path, config, message):
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(config))
    result = run_snakemake("-n", "--configfile", path)
    assert result.returncode != 0
    output = result.stdout + result.stderr
    assert message in output, output
    assert "rule shapes" not in result.stdout


@pytest.mark.parametrize("name", ["smoke", "config", "paper", "tradeoff"])
def test_stock_configs_are_valid(name):
    from config_check import config_problems

    config = yaml.safe_load((ROOT / "config" / f"{name}.yaml").read_text())
    assert config_problems(config, ROOT / "workflow" / "schemas" / "config.schema.yaml") == []


@pytest.mark.parametrize("name", ["smoke", "config", "paper", "tradeoff"])
def test_every_preset_keeps_the_walls_stress_cap(name):
    # a stress-driven wall exerts at most m v_limit / (dt A): a preset with a longer step
    # and the default speed limit caps the confining stress and the run is refused
    # (check_wall_speed_limit), so every preset keeps the default's v_limit / dt
    from config_check import preset_physics
    from snakemake.utils import validate

    config = yaml.safe_load((ROOT / "config" / f"{name}.yaml").read_text())
    explicit = dict(config.get("physics", {}))
    validate(config, str(ROOT / "workflow" / "schemas" / "config.schema.yaml"))
    default = config["physics"]
    for preset, physics in preset_physics(config, explicit).items():
        ratio = physics["wall_speed_limit"] / physics["dt"]
        assert ratio >= default["wall_speed_limit"] / default["dt"] * (1 - 1e-12), (name, preset, physics)


def test_every_schema_key_has_type_range_and_description():
    from config_check import resolve

    schema = yaml.safe_load((ROOT / "workflow" / "schemas" / "config.schema.yaml").read_text())

    def walk(node, path):
        for key, child in node.get("properties", {}).items():
            where = f"{path}.{key}".lstrip(".")
            child = resolve(schema, child)  # a key validated as another ("$ref") has that key's type and range
            assert "type" in child and "description" in child, where
            if child["type"] == "object":
                assert child.get("additionalProperties") is False, where
                walk(child, where)
            elif child["type"] in ("integer", "number"):
                assert "minimum" in child or "exclusiveMinimum" in child, where
                assert "maximum" in child, where

    walk(schema, "")
