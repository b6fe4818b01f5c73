# The reproduction table: every number the paper states beside ours, from the tables
# of protocol.smk and shapes.smk; ours is the mean over a sample's replicas, with
# their spread. A sample not in SAMPLES keeps its rows, with `ours` empty and the
# reason in the note.


rule reproduction_table:
    input:
        series=expand(f"{RESULTS}/tables/{{sample}}_series.csv", sample=RUNS),
        snapshots=expand(f"{RESULTS}/tables/{{sample}}_snapshots.csv", sample=RUNS),
        connectivity=expand(f"{RESULTS}/tables/{{sample}}_connectivity.csv", sample=RUNS),
        packing=expand(f"{RESULTS}/{{sample}}/compress.h5", sample=RUNS),
        shapes=f"{RESULTS}/tables/shape_statistics.csv",
    output:
        csv=f"{RESULTS}/tables/reproduction.csv",
        markdown=f"{RESULTS}/tables/reproduction.md",
    params:
        samples=RUNS,
        study=STUDY,
        # critical state: the mean over the rows with eps_q >= this fraction of the test's largest eps_q
        critical_fraction=0.75,
        # half-width in eps_q of the psi estimator, as the stress_dilatancy_figure rule's
        window=0.02,
    log:
        f"{LOGS}/reproduction_table.log",
    benchmark:
        f"{BENCHMARKS}/reproduction_table.tsv"
    threads: 1
    conda:
        "../envs/figures.yaml"
    script:
        "../scripts/reproduction_table.py"


# The paper's qualitative trends (S1 against S2, the contact classes), each one
# inequality on the reproduction table's values, with its verdict.
rule trends_table:
    input:
        f"{RESULTS}/tables/reproduction.csv",
    output:
        csv=f"{RESULTS}/tables/trends.csv",
        markdown=f"{RESULTS}/tables/trends.md",
    params:
        study=STUDY,
    log:
        f"{LOGS}/trends_table.log",
    benchmark:
        f"{BENCHMARKS}/trends_table.tsv"
    threads: 1
    conda:
        "../envs/figures.yaml"
    script:
        "../scripts/trends_table.py"


rule tables_all:
    input:
        rules.reproduction_table.output,
        rules.trends_table.output,
