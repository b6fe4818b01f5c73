# The speed/accuracy trade study (docs/tradeoff.md): small S1 and S2 samples prepared and
# sheared at each value of each knob, one knob at a time around the study's physics,
# against a reference at the most accurate settings over several seeds. The runs reuse
# the protocol's rules and flag builders; only their settings and paths differ.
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


# one thread per run: the runs are small, so they run side by side instead, and every
# run's cost is measured on the same footing
use rule compress as tradeoff_compress with:
    input:
        **PROGRAM_INPUTS,
        packing=lambda wildcards: (
            f"{TRADEOFF_DIR}/runs/{wildcards.sample}/deposit-N{TRADEOFF.particles(wildcards.sample, wildcards.run)}"
            f"-seed{wildcards.seed}.h5"
        ),
    output:
        f"{TRADEOFF_RUN}/compress.h5",
    params:
        program=POLYSHEAR,
        flags=lambda wildcards: compress_flags(wildcards, TRADEOFF.physics(wildcards.sample, wildcards.run)),
    log:
        f"{TRADEOFF_LOG}/compress.log",
    benchmark:
        f"{TRADEOFF_BENCHMARK}/compress.tsv"
    threads: 1


use rule shear as tradeoff_shear with:
    input:
        **PROGRAM_INPUTS,
        packing=f"{TRADEOFF_RUN}/compress.h5",
    output:
        f"{TRADEOFF_RUN}/shear.h5",
    params:
        program=POLYSHEAR,
        flags=lambda wildcards: shear_flags(
            wildcards, TRADEOFF.physics(wildcards.sample, wildcards.run), TRADEOFF.shear(wildcards.sample, wildcards.run)
        ),
    log:
        f"{TRADEOFF_LOG}/shear.log",
    benchmark:
        f"{TRADEOFF_BENCHMARK}/shear.tsv"
    threads: 1


use rule series_table as tradeoff_series with:
    input:
        **PROGRAM_INPUTS,
        shear=f"{TRADEOFF_RUN}/shear.h5",
    output:
        f"{TRADEOFF_RUN}/series.csv",
    params:
        program=POLYSHEAR,
    log:
        f"{TRADEOFF_LOG}/series.log",
    benchmark:
        f"{TRADEOFF_BENCHMARK}/series.tsv"


use rule analyze as tradeoff_analyze with:
    input:
        **PROGRAM_INPUTS,
        shear=f"{TRADEOFF_RUN}/shear.h5",
    output:
        snapshots=f"{TRADEOFF_RUN}/snapshots.csv",
        angular=f"{TRADEOFF_RUN}/angular.csv",
        pdf=f"{TRADEOFF_RUN}/force_pdf.csv",
        connectivity=f"{TRADEOFF_RUN}/connectivity.csv",
    params:
        program=POLYSHEAR,
    log:
        f"{TRADEOFF_LOG}/analyze.log",
    benchmark:
        f"{TRADEOFF_BENCHMARK}/analyze.tsv"


rule tradeoff_table:
    input:
        series=TRADEOFF.files(f"{TRADEOFF_RUN}/series.csv"),
        snapshots=TRADEOFF.files(f"{TRADEOFF_RUN}/snapshots.csv"),
        shear=TRADEOFF.files(f"{TRADEOFF_RUN}/shear.h5"),
        packing=TRADEOFF.files(f"{TRADEOFF_RUN}/compress.h5"),
        compress_cost=TRADEOFF.files(f"{TRADEOFF_BENCHMARK}/compress.tsv"),
        shear_cost=TRADEOFF.files(f"{TRADEOFF_BENCHMARK}/shear.tsv"),
    output:
        csv=f"{TRADEOFF_DIR}/tradeoff.csv",
        markdown=f"{TRADEOFF_DIR}/tradeoff.md",
    params:
        rows=TRADEOFF.identities(),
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
