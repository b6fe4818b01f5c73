# Config validation, paths and the program, shared by every rule file.
import json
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
PYTHON = "/usr/bin/python3"
SCRIPTS = "workflow/scripts"
# the whole resolved config, recorded in every output; it is not a rule param, so
# changing one stage's knob reruns only the rules whose params change
PROVENANCE_CONFIG = shlex.quote(json.dumps(config, sort_keys=True))
