# Config validation, paths and the program, shared by every rule file.
import glob
import json
import os
import shlex
import sys

sys.path.insert(0, str(Path(workflow.basedir) / "workflow" / "scripts"))
from config_check import check_config, preset_physics  # noqa: E402

from snakemake.utils import validate  # noqa: E402

# our own pass first: one line per problem, naming the key and the allowed range;
# snakemake's validate then fills the defaults the schema declares
SCHEMA = str(Path(workflow.basedir) / "workflow" / "schemas" / "config.schema.yaml")
check_config(config, SCHEMA)
# the physics keys the config writes itself, which win over physics_preset's
EXPLICIT_PHYSICS = dict(config.get("physics", {}))
validate(config, SCHEMA)
# the physics each preset gives this study; the study runs the one physics_preset names
PRESET_PHYSICS = preset_physics(config, EXPLICIT_PHYSICS)
config["physics"] = PRESET_PHYSICS[config["physics_preset"]]

STUDY = config["study"]
RESULTS = f"results/{STUDY}"
LOGS = f"{RESULTS}/logs"
BENCHMARKS = f"{RESULTS}/benchmarks"
POLYSHEAR = "build/polyshear"
# what a rule that runs the program (POLYSHEAR, built by onstart, build.smk) takes as
# input besides its data: PHYSICS_VERSION, which by policy changes with any change that
# moves a result, and whose change (its text, not its timestamp: Snakemake compares a
# small input's checksum) reruns every stage that runs the program; a rebuild alone
# reruns nothing
PHYSICS_VERSION = "PHYSICS_VERSION"
PROGRAM_INPUTS = dict(physics_version=PHYSICS_VERSION)
SHAPES = config["shapes"]
# the samples of the study, in paper order: S1 polyhedra, S2 spheres (each enabled
# unless samples.<S>.enabled is false)
SAMPLES = [name for name in ("S1", "S2") if config["samples"][name]["enabled"]]
# samples made of polyhedra: their deposit draws shapes from the library
POLYHEDRON_SAMPLES = ["S1"]
# replica k of a sample (k = 2..replicas) is the run "<sample>-r<k>": the same
# protocol from a deposit drawn with seed + k - 1; replica 1 is the sample itself
REPLICAS = config["replicas"]


# The program's command line of each stage that the study and the trade study both
# run, from the placeholders of the files (their rules declare them differently):
# one place, so that the two cannot drift apart.
def compress_command(packing, output):
    return f"{{params.program}} compress -i {packing} -o {output} {{params.flags}} --threads {{threads}}"


def shear_command(packing, output):
    return f"{{params.program}} shear -i {packing} -o {output} {{params.flags}} --threads {{threads}}"


def series_command(shear, series):
    return f"{{params.program}} export {shear} --series {series}"


def analyze_command(shear, snapshots, angular, pdf, connectivity):
    return (f"{{params.program}} analyze {shear} --snapshots {snapshots} --angular {angular} --pdf {pdf}"
            f" --connectivity {connectivity}")


def file_of(template):
    """A path template's file for a job's wildcards, for params that name files the
    rule does not declare (the trade study's data files beside its status files)."""
    return lambda wildcards: template.format(**wildcards)


def replica_runs(sample):
    return [sample] + [f"{sample}-r{k}" for k in range(2, REPLICAS + 1)]


def base_sample(run):
    return run.split("-r")[0]


def run_threads(wildcards):
    """The threads of a run's compression and shear: its sample's own, else the study's."""
    return config["samples"][base_sample(wildcards.sample)]["threads"] or config["threads"]


def replica_seed(run):
    return config["seed"] + (int(run.split("-r")[1]) - 1 if "-r" in run else 0)


# every run of the study: each sample's replicas, samples in paper order
RUNS = [run for sample in SAMPLES for run in replica_runs(sample)]


wildcard_constraints:
    sample="|".join(RUNS),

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
        f" --generator {SHAPES['generator']} --cut-depth {SHAPES['cut_depth']}"
        f" --jitter {SHAPES['radial_jitter']} --min-face-angle {SHAPES['min_face_angle_deg']}"
    )


def physics_flags(physics):
    """The program's flags for a physics dict (the config's, or a trade-study variant's)."""
    # the skin is in smallest radii in the config, in metres for the program
    margin = physics["margin"] * min(config["deposit"]["diameters"]) / 2
    return (
        f"--friction {physics['friction']} --wall-friction {physics['wall_friction']}"
        f" --restitution {physics['restitution']} --dt {physics['dt']} --theta {physics['theta']}"
        f" --tolerance {physics['tolerance']} --max-sweeps {physics['max_sweeps']}"
        f" --sweep-method {physics['sweep_method']}"
        f" --gravity {physics['gravity']} --confining {physics['confining']}"
        f" --face-points {physics['face_points']} --feature-tolerance {physics['feature_tolerance']}"
        f" --class-tolerance {physics['class_tolerance']}"
        f" --wall-speed-limit {physics['wall_speed_limit']} --margin {margin}"
        f" --overlap-allowance {physics['overlap_allowance']}"
        + subspace_flags(physics)
    )


def subspace_flags(physics):
    """The subspace-step flags (nncg takes none, whatever they say), and the Newton finish
    when it is on (off, the flag is left out, so that the commands of studies run before it
    existed do not change and Snakemake does not rerun them)."""
    flags = f" --subspace-every {physics['subspace_every']} --subspace-iterations {physics['subspace_iterations']}"
    if physics["newton_points"] > 0:
        flags += f" --newton-points {physics['newton_points']}"
    return flags


def deposit_shapes(wildcards):
    """The shape library a sample's deposit draws from (none for spheres)."""
    return [f"{RESULTS}/shapes.h5"] if base_sample(wildcards.sample) in POLYHEDRON_SAMPLES else []


def deposit_flags(wildcards, particles=None, seed=None):
    """The deposit's flags; particles and seed, when given, replace the sample's."""
    deposit = config["deposit"]
    sample = config["samples"][base_sample(wildcards.sample)]
    particles = sample["particles"] if particles is None else particles
    seed = replica_seed(wildcards.sample) if seed is None else seed
    initial = sample.get("initial_solid_fraction", deposit["initial_solid_fraction"])
    shapes = "".join(f" --shapes {shlex.quote(path)}" for path in deposit_shapes(wildcards))
    return (
        f"--particles {particles} --seed {seed}{shapes}"
        f" --diameters {' '.join(map(str, deposit['diameters']))}"
        f" --fractions {' '.join(map(str, deposit['fractions']))}"
        f" --density {deposit['density']} --initial-solid-fraction {initial}"
        f" --target-solid-fraction {deposit['target_solid_fraction']}"
        f" --aspect-ratio {deposit['aspect_ratio']} --wall-mass-factor {deposit['wall_mass_factor']}"
    )


def compaction_flag(friction):
    return "" if friction is None else f" --compaction-friction {friction}"


def compress_flags(wildcards, physics=None):
    """The compression's flags; physics, when given, replaces the config's."""
    compress = config["compress"]
    return physics_flags(physics or config["physics"]) + (
        f" --kinetic-tolerance {compress['kinetic_tolerance']}"
        f" --stress-tolerance {compress['stress_tolerance']}"
        f" --quiet-time {compress['quiet_time']} --max-time {compress['max_time']}"
        f" --max-wall-time {compress['max_wall_time']}"
        f" --checkpoint-every {compress['checkpoint_every']} --discard-stale-checkpoint"
        + compaction_flag(config["samples"][base_sample(wildcards.sample)]["compaction_friction"])
    )


def shear_flags(wildcards, physics=None, shear=None):
    """The shear's flags; physics, when given, replaces the config's, and the keys of
    shear, when given, replace those of the config's shear section."""
    shear = {**config["shear"], **(shear or {})}
    return physics_flags(physics or config["physics"]) + (
        f" --velocity {shear['velocity']} --max-strain {shear['max_strain']}"
        f" --snapshots {' '.join(map(str, shear['snapshots']))}"
        f" --series-every {shear['series_every']} --checkpoint-every {shear['checkpoint_every']}"
        " --discard-stale-checkpoint"
    )
