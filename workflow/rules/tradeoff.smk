# The speed/accuracy trade study (docs/tradeoff.md): small S1 and S2 samples prepared and
# sheared at each value of each knob, one knob at a time around the study's physics,
# against a reference at the most accurate settings over several seeds. The runs reuse
# the protocol's deposit rule and flag builders; their stages are rules of their own,
# which record a failure instead of stopping the workflow (below).
import re

from tradeoff_runs import TradeoffRuns

TRADEOFF = TradeoffRuns(config, PRESET_PHYSICS, SAMPLES, POLYHEDRON_SAMPLES)
TRADEOFF_DIR = f"{RESULTS}/tradeoff"
TRADEOFF_RUN = f"{TRADEOFF_DIR}/runs/{{sample}}/{{run}}/seed{{seed}}"
TRADEOFF_LOG = f"{LOGS}/tradeoff/{{sample}}/{{run}}/seed{{seed}}"
TRADEOFF_BENCHMARK = f"{BENCHMARKS}/tradeoff/{{sample}}/{{run}}/seed{{seed}}"


wildcard_constraints:
    run="|".join(map(re.escape, TRADEOFF.run_names())) or "no-run",
    seed=r"\d\d*",
    particles=r"\d\d*",


# one deposit per sample, size and seed, shared by the runs that compress it
use rule deposit as tradeoff_deposit with:
    output:
        f"{TRADEOFF_DIR}/runs/{{sample}}/deposit-N{{particles}}-seed{{seed}}.h5",
    params:
        program=POLYSHEAR,
        flags=lambda wildcards: deposit_flags(wildcards, int(wildcards.particles), int(wildcards.seed)),
    log:
        f"{LOGS}/tradeoff/{{sample}}/deposit-N{{particles}}-seed{{seed}}.log",
    benchmark:
        f"{BENCHMARKS}/tradeoff/{{sample}}/deposit-N{{particles}}-seed{{seed}}.tsv"


# A run that fails under a setting is a result of the trade study, not a reason to
# lose the others: each stage of a run (compress, shear, the series export, analyze)
# runs through tradeoff_stage.py, which records the program's exit status and the last
# line of its log in the stage's status file (its one declared output) and exits 0; a
# stage after an unfinished one does not run and passes that status on, so that a
# run's analyze.status says whether it finished and, if not, why. The data files
# (compress.h5, shear.h5, series.csv, snapshots.csv, ...) are written beside the
# statuses, undeclared: they exist only where the stage finished. To retry a failed
# run, delete its status files (or --forcerun the stage). The study's own stages
# (protocol.smk) still stop the workflow when they fail.
TRADEOFF_STAGE = (
    f"{shlex.quote(sys.executable)} {shlex.quote(str(Path(workflow.basedir) / 'workflow' / 'scripts' / 'tradeoff_stage.py'))}"
)


# one thread per run: the runs are small, so they run side by side instead, and every
# run's cost is measured on the same footing
rule tradeoff_compress:
    input:
        **PROGRAM_INPUTS,
        packing=lambda wildcards: (
            f"{TRADEOFF_DIR}/runs/{wildcards.sample}/deposit-N{TRADEOFF.particles(wildcards.sample, wildcards.run)}"
            f"-seed{wildcards.seed}.h5"
        ),
    output:
        status=f"{TRADEOFF_RUN}/compress.status",
    params:
        program=POLYSHEAR,
        flags=lambda wildcards: compress_flags(wildcards, TRADEOFF.physics(wildcards.sample, wildcards.run)),
        packing=file_of(f"{TRADEOFF_RUN}/compress.h5"),
    log:
        f"{TRADEOFF_LOG}/compress.log",
    benchmark:
        f"{TRADEOFF_BENCHMARK}/compress.tsv"
    threads: 1
    conda:
        "../envs/polyshear.yaml"
    shell:
        f"{TRADEOFF_STAGE} --stage compress --status {{output.status}} --log {{log}} -- "
        + compress_command("{input.packing}", "{params.packing}")


rule tradeoff_shear:
    input:
        **PROGRAM_INPUTS,
        compress=f"{TRADEOFF_RUN}/compress.status",
    output:
        status=f"{TRADEOFF_RUN}/shear.status",
    params:
        program=POLYSHEAR,
        flags=lambda wildcards: shear_flags(
            wildcards, TRADEOFF.physics(wildcards.sample, wildcards.run), TRADEOFF.shear(wildcards.sample, wildcards.run)
        ),
        packing=file_of(f"{TRADEOFF_RUN}/compress.h5"),
        shear=file_of(f"{TRADEOFF_RUN}/shear.h5"),
    log:
        f"{TRADEOFF_LOG}/shear.log",
    benchmark:
        f"{TRADEOFF_BENCHMARK}/shear.tsv"
    threads: 1
    conda:
        "../envs/polyshear.yaml"
    shell:
        f"{TRADEOFF_STAGE} --stage shear --status {{output.status}} --log {{log}} --after {{input.compress}} -- "
        + shear_command("{params.packing}", "{params.shear}")


rule tradeoff_series:
    input:
        **PROGRAM_INPUTS,
        shear=f"{TRADEOFF_RUN}/shear.status",
    output:
        status=f"{TRADEOFF_RUN}/series.status",
    params:
        program=POLYSHEAR,
        shear=file_of(f"{TRADEOFF_RUN}/shear.h5"),
        series=file_of(f"{TRADEOFF_RUN}/series.csv"),
    log:
        f"{TRADEOFF_LOG}/series.log",
    benchmark:
        f"{TRADEOFF_BENCHMARK}/series.tsv"
    threads: 1
    conda:
        "../envs/polyshear.yaml"
    shell:
        f"{TRADEOFF_STAGE} --stage series --status {{output.status}} --log {{log}} --after {{input.shear}} -- "
        + series_command("{params.shear}", "{params.series}")


# after the series too, so that analyze.status is the run's last word
rule tradeoff_analyze:
    input:
        **PROGRAM_INPUTS,
        shear=f"{TRADEOFF_RUN}/shear.status",
        series=f"{TRADEOFF_RUN}/series.status",
    output:
        status=f"{TRADEOFF_RUN}/analyze.status",
    params:
        program=POLYSHEAR,
        shear=file_of(f"{TRADEOFF_RUN}/shear.h5"),
        snapshots=file_of(f"{TRADEOFF_RUN}/snapshots.csv"),
        angular=file_of(f"{TRADEOFF_RUN}/angular.csv"),
        pdf=file_of(f"{TRADEOFF_RUN}/force_pdf.csv"),
        connectivity=file_of(f"{TRADEOFF_RUN}/connectivity.csv"),
    log:
        f"{TRADEOFF_LOG}/analyze.log",
    benchmark:
        f"{TRADEOFF_BENCHMARK}/analyze.tsv"
    threads: 1
    conda:
        "../envs/polyshear.yaml"
    shell:
        f"{TRADEOFF_STAGE} --stage analyze --status {{output.status}} --log {{log}}"
        " --after {input.shear} --after {input.series} -- "
        + analyze_command("{params.shear}", "{params.snapshots}", "{params.angular}", "{params.pdf}",
                          "{params.connectivity}")


# a run's files are read only where its analyze.status says it finished
rule tradeoff_table:
    input:
        status=TRADEOFF.files(f"{TRADEOFF_RUN}/analyze.status"),
        compress_cost=TRADEOFF.files(f"{TRADEOFF_BENCHMARK}/compress.tsv"),
        shear_cost=TRADEOFF.files(f"{TRADEOFF_BENCHMARK}/shear.tsv"),
    output:
        csv=f"{TRADEOFF_DIR}/tradeoff.csv",
        effects=f"{TRADEOFF_DIR}/effects.csv",
        markdown=f"{TRADEOFF_DIR}/tradeoff.md",
    params:
        rows=TRADEOFF.identities(),
        series=TRADEOFF.files(f"{TRADEOFF_RUN}/series.csv"),
        snapshots=TRADEOFF.files(f"{TRADEOFF_RUN}/snapshots.csv"),
        shear=TRADEOFF.files(f"{TRADEOFF_RUN}/shear.h5"),
        packing=TRADEOFF.files(f"{TRADEOFF_RUN}/compress.h5"),
        study=STUDY,
        # critical state: the mean over the rows with eps_q >= this fraction of the run's largest eps_q
        critical_fraction=0.75,
    log:
        f"{LOGS}/tradeoff/table.log",
    benchmark:
        f"{BENCHMARKS}/tradeoff/table.tsv"
    threads: 1
    conda:
        "../envs/figures.yaml"
    script:
        "../scripts/tradeoff_table.py"


rule pareto_figure:
    input:
        f"{TRADEOFF_DIR}/tradeoff.csv",
        f"{TRADEOFF_DIR}/effects.csv",
    output:
        png=f"{TRADEOFF_DIR}/pareto.png",
        pdf=f"{TRADEOFF_DIR}/pareto.pdf",
    params:
        dpi=config["figures"]["dpi"],
    log:
        f"{LOGS}/tradeoff/pareto.log",
    benchmark:
        f"{BENCHMARKS}/tradeoff/pareto.tsv"
    threads: 1
    conda:
        "../envs/figures.yaml"
    script:
        "../scripts/pareto_figure.py"


rule tradeoff_all:
    input:
        rules.tradeoff_table.output,
        rules.pareto_figure.output,
