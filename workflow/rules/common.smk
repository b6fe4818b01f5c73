# Config validation, paths and the program, shared by every rule file.
import glob
import json
import os
import shlex
import sys

sys.path.insert(0, str(Path(workflow.basedir) / "workflow" / "scripts"))
from config_check import check_config  # noqa: E402

from snakemake.utils import validate  # noqa: E402

# our own pass first: one line per problem, naming the key and the allowed range;
# snakemake's validate then fills the defaults the schema declares
SCHEMA = str(Path(workflow.basedir) / "workflow" / "schemas" / "config.schema.yaml")
check_config(config, SCHEMA)
validate(config, SCHEMA)

STUDY = config["study"]
RESULTS = f"results/{STUDY}"
LOGS = f"{RESULTS}/logs"
BENCHMARKS = f"{RESULTS}/benchmarks"
POLYSHEAR = "build/polyshear"
SHAPES = config["shapes"]

# the whole resolved config, recorded by the program in every output it writes; it
# travels in the environment, not as a rule param, so that changing one stage's knob
# reruns only the rules whose own params change
os.environ.update(POLYSHEAR_PROVENANCE_CONFIG=json.dumps(config, sort_keys=True))


def shapes_source_flags(wildcards):
    if SHAPES["import"]:
        return "--import " + " ".join(shlex.quote(path) for path in SHAPES["import"])
    return (
        f"--count {SHAPES['count']} --seed {config['seed']}"
        f" --min-vertices {SHAPES['min_vertices']} --max-vertices {SHAPES['max_vertices']}"
        f" --mean-vertices {SHAPES['mean_vertices']}"
        f" --elongation {SHAPES['elongation'][0]} {SHAPES['elongation'][1]}"
        f" --flatness {SHAPES['flatness'][0]} {SHAPES['flatness'][1]}"
        f" --jitter {SHAPES['radial_jitter']} --min-face-angle {SHAPES['min_face_angle_deg']}"
    )
